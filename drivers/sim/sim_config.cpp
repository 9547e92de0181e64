#include "drivers/sim/sim_config.hpp"

#include <cmath>
#include <filesystem>

#include "drivers/sim/yaml_fields.hpp"

namespace poise::sim {
namespace {

double from_name_to_deg(const YAML::Node& n, const std::string& file, const std::string& field) {
  const std::string s = yaml::as<std::string>(n, file, field);
  if (s == "front") return 0.0;
  if (s == "left") return 90.0;
  if (s == "back") return 180.0;
  if (s == "right") return 270.0;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(file, field, "must be front, back, left, right or an angle in degrees");
  }
}

std::array<double, 3> vec3(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n || !n.IsSequence() || n.size() != 3) throw ConfigError(file, field, "must be [x, y, z]");
  return {yaml::as<double>(n[0], file, field), yaml::as<double>(n[1], file, field),
          yaml::as<double>(n[2], file, field)};
}

void load_axis(const YAML::Node& n, const std::string& file, const std::string& path,
               ImuAxisParams& a) {
  if (!n) return;
  yaml::opt(n, "lsb", file, path, a.lsb);
  yaml::opt(n, "range", file, path, a.range);
  yaml::opt(n, "noise_sigma", file, path, a.noise_sigma);
  yaml::opt(n, "bias_sigma", file, path, a.bias_sigma);
  yaml::opt(n, "scale_sigma", file, path, a.scale_sigma);
  yaml::opt(n, "bandwidth_hz", file, path, a.bandwidth_hz);
  yaml::require_positive(a.range, file, path + ".range");
  if (a.lsb < 0 || a.noise_sigma < 0 || a.bias_sigma < 0 || a.scale_sigma < 0 ||
      a.bandwidth_hz < 0) {
    throw ConfigError(file, path, "lsb, noise, bias, scale and bandwidth must not be negative");
  }
}

PushPreset load_preset(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (!n) throw ConfigError(file, path, "is missing");
  PushPreset p;
  p.sagittal_Nm = yaml::get<double>(n, "sagittal_Nm", file, path);
  p.coronal_Nm = yaml::get<double>(n, "coronal_Nm", file, path);
  p.duration_s = yaml::get<double>(n, "duration_s", file, path);
  yaml::require_positive(p.sagittal_Nm, file, path + ".sagittal_Nm");
  yaml::require_positive(p.coronal_Nm, file, path + ".coronal_Nm");
  yaml::require_positive(p.duration_s, file, path + ".duration_s");
  return p;
}

}  // namespace

SimConfig load_sim_config(const std::string& path) {
  const YAML::Node root = yaml::load_file(path);
  SimConfig c;
  c.file = path;
  const auto dir = std::filesystem::path(path).parent_path();
  c.robot = load_robot_yaml((dir / yaml::get<std::string>(root, "robot", path, "")).string());
  const RobotYaml& r = c.robot;

  yaml::opt(root, "seed", path, "", c.seed);
  if (root["mode"]) {
    const std::string m = yaml::as<std::string>(root["mode"], path, "mode");
    if (m == "lockstep") {
      c.mode = SimMode::kLockstep;
    } else if (m == "realtime") {
      c.mode = SimMode::kRealTime;
    } else {
      throw ConfigError(path, "mode", "must be lockstep or realtime");
    }
  }
  yaml::opt(root, "settle_s", path, "", c.settle_s);
  yaml::opt(root, "realtime_max_catchup_s", path, "", c.realtime_max_catchup_s);
  if (c.settle_s < 0) throw ConfigError(path, "settle_s", "must not be negative");
  yaml::require_positive(c.realtime_max_catchup_s, path, "realtime_max_catchup_s");

  if (const YAML::Node n = root["physics"]) {
    SimPhysics& p = c.physics;
    yaml::opt(n, "timestep_s", path, "physics", p.timestep_s);
    yaml::opt(n, "servo_substeps", path, "physics", p.servo_substeps);
    yaml::opt(n, "foot_friction", path, "physics", p.foot_friction);
    if (n["contact_solref"]) {
      const YAML::Node s = n["contact_solref"];
      if (!s.IsSequence() || s.size() != 2) {
        throw ConfigError(path, "physics.contact_solref", "must be [timeconst_s, dampratio]");
      }
      p.contact_solref = {yaml::as<double>(s[0], path, "physics.contact_solref"),
                          yaml::as<double>(s[1], path, "physics.contact_solref")};
    }
    yaml::opt(n, "joint_armature_kgm2", path, "physics", p.joint_armature_kgm2);
    yaml::opt(n, "joint_frictionloss_Nm", path, "physics", p.joint_frictionloss_Nm);
    yaml::opt(n, "joint_damping_Nms", path, "physics", p.joint_damping_Nms);
    yaml::require_positive(p.timestep_s, path, "physics.timestep_s");
    if (p.timestep_s > 0.005) throw ConfigError(path, "physics.timestep_s", "must be <= 0.005 s");
    if (p.servo_substeps < 1 || p.servo_substeps > 20) {
      throw ConfigError(path, "physics.servo_substeps", "must be in 1..20");
    }
    yaml::require_positive(p.foot_friction, path, "physics.foot_friction");
    if (p.joint_armature_kgm2 < 0 || p.joint_frictionloss_Nm < 0 || p.joint_damping_Nms < 0) {
      throw ConfigError(path, "physics", "armature, friction loss and damping must be >= 0");
    }
  }

  // The servo's own pulse mapping is the nominal one from the robot YAML.
  c.servo.neutral_us = r.neutral_us;
  c.servo.us_per_rad = r.us_per_rad;
  if (const YAML::Node n = root["servo"]) {
    yaml::opt(n, "stall_torque_Nm", path, "servo", c.servo.stall_torque_Nm);
    yaml::opt(n, "noload_speed_radps", path, "servo", c.servo.noload_speed_radps);
    yaml::opt(n, "full_duty_error_rad", path, "servo", c.servo.full_duty_error_rad);
    yaml::opt(n, "deadband_us", path, "servo", c.servo.deadband_us);
    yaml::opt(n, "derivative_s", path, "servo", c.servo.derivative_s);
    yaml::opt(n, "backlash_rad", path, "servo", c.servo.backlash_rad);
    yaml::opt(n, "gear_friction_Nm", path, "servo", c.servo.gear_friction_Nm);
    yaml::opt(n, "friction_speed_radps", path, "servo", c.servo.friction_speed_radps);
  }
  // The rotor is the joint's armature (the rotor reflected through the gears), unless given.
  c.servo.rotor_inertia_kgm2 = c.physics.joint_armature_kgm2;
  if (const YAML::Node n = root["servo"])
    yaml::opt(n, "rotor_inertia_kgm2", path, "servo", c.servo.rotor_inertia_kgm2);
  if (c.servo.rotor_inertia_kgm2 < 0)
    throw ConfigError(path, "servo.rotor_inertia_kgm2", "must be >= 0");
  yaml::require_positive(c.servo.stall_torque_Nm, path, "servo.stall_torque_Nm");
  yaml::require_positive(c.servo.noload_speed_radps, path, "servo.noload_speed_radps");
  yaml::require_positive(c.servo.full_duty_error_rad, path, "servo.full_duty_error_rad");
  if (c.servo.deadband_us < 0 || c.servo.backlash_rad < 0 || c.servo.gear_friction_Nm < 0 ||
      c.servo.derivative_s < 0) {
    throw ConfigError(path, "servo",
                      "deadband_us, derivative_s, backlash_rad, gear_friction_Nm must be >= 0");
  }
  yaml::require_positive(c.servo.friction_speed_radps, path, "servo.friction_speed_radps");

  c.current.idle_A = r.idle_A;
  c.current.torque_constant_Nm_per_A = r.torque_constant_Nm_per_A;
  if (const YAML::Node n = root["current"]) {
    yaml::opt(n, "noload_A", path, "current", c.current.noload_A);
    yaml::opt(n, "noload_full_speed_radps", path, "current", c.current.noload_full_speed_radps);
  }
  yaml::require_positive(c.current.torque_constant_Nm_per_A, r.file,
                         "current_sense.torque_constant_Nm_per_A");
  yaml::require_positive(c.current.noload_full_speed_radps, path,
                         "current.noload_full_speed_radps");

  SensingChainParams& ch = c.chain;
  ch.shunt_ohm = r.shunt_ohm;
  ch.gain_V_per_V = r.gain_V_per_V;
  ch.adc_vref_V = r.vref_V;
  ch.adc_bits = static_cast<int>(r.adc_bits);
  ch.filter_R_ohm = 1000.0;
  ch.filter_C_F = r.filter_tau_s / ch.filter_R_ohm;
  if (const YAML::Node n = root["sensing_chain"]) {
    yaml::opt(n, "filter_R_ohm", path, "sensing_chain", ch.filter_R_ohm);
    yaml::opt(n, "filter_C_F", path, "sensing_chain", ch.filter_C_F);
    yaml::opt(n, "adc_noise_V", path, "sensing_chain", ch.adc_noise_V);
    yaml::opt(n, "pwm_hz", path, "sensing_chain", ch.pwm_hz);
    yaml::opt(n, "full_duty_A", path, "sensing_chain", ch.full_duty_A);
    yaml::opt(n, "min_duty", path, "sensing_chain", ch.min_duty);
    yaml::opt(n, "amp_vmax_V", path, "sensing_chain", ch.amp_vmax_V);
  }
  yaml::require_positive(ch.filter_R_ohm, path, "sensing_chain.filter_R_ohm");
  yaml::require_positive(ch.filter_C_F, path, "sensing_chain.filter_C_F");
  yaml::require_positive(ch.pwm_hz, path, "sensing_chain.pwm_hz");
  yaml::require_positive(ch.full_duty_A, path, "sensing_chain.full_duty_A");
  yaml::require_positive(ch.amp_vmax_V, path, "sensing_chain.amp_vmax_V");
  if (!(ch.min_duty > 0 && ch.min_duty <= 1)) {
    throw ConfigError(path, "sensing_chain.min_duty", "must be in (0, 1]");
  }
  if (ch.adc_noise_V < 0) throw ConfigError(path, "sensing_chain.adc_noise_V", "must be >= 0");
  if (ch.adc_bits < 1 || ch.adc_bits > 16) {
    throw ConfigError(r.file, "current_sense.adc_bits", "must be in 1..16");
  }
  if (r.channel_joint.size() > 16) {
    throw ConfigError(r.file, "current_sense.channels", "at most 16 channels");
  }

  if (const YAML::Node n = root["imu"]) {
    load_axis(n["gyro"], path, "imu.gyro", c.imu.gyro);
    load_axis(n["accel"], path, "imu.accel", c.imu.accel);
  }

  if (const YAML::Node n = root["ground_truth"]) {
    yaml::opt(n, "fall_tilt_deg", path, "ground_truth", c.fall_tilt_deg);
    yaml::opt(n, "fall_height_frac", path, "ground_truth", c.fall_height_frac);
    yaml::opt(n, "unstable_speed", path, "ground_truth", c.unstable_speed);
    yaml::require_positive(c.fall_tilt_deg, path, "ground_truth.fall_tilt_deg");
    yaml::require_positive(c.unstable_speed, path, "ground_truth.unstable_speed");
  }

  const YAML::Node pushes = root["pushes"];
  if (!pushes) throw ConfigError(path, "pushes", "is missing");
  yaml::opt(pushes, "duration_s", path, "pushes", c.push_duration_s);
  yaml::require_positive(c.push_duration_s, path, "pushes.duration_s");
  if (pushes["shape"]) {
    const std::string s = yaml::as<std::string>(pushes["shape"], path, "pushes.shape");
    if (s == "halfsine") {
      c.push_shape = PushShape::kHalfSine;
    } else if (s == "rect") {
      c.push_shape = PushShape::kRect;
    } else {
      throw ConfigError(path, "pushes.shape", "must be halfsine or rect");
    }
  }
  const YAML::Node presets = pushes["presets"];
  if (!presets) throw ConfigError(path, "pushes.presets", "is missing");
  c.soft = load_preset(presets["soft"], path, "pushes.presets.soft");
  c.medium = load_preset(presets["medium"], path, "pushes.presets.medium");

  const YAML::Node regions = pushes["regions"];
  if (!regions || !regions.IsMap()) throw ConfigError(path, "pushes.regions", "is missing");
  for (const auto& kv : regions) {
    const std::string name = kv.first.as<std::string>();
    const std::string f = "pushes.regions." + name;
    int idx = 0;
    for (int k = 1; k <= kPushRegions; ++k) {
      if (name == push_region_name(k)) idx = k;
    }
    if (idx == 0) throw ConfigError(path, f, "is not a region (R1 .. R10)");
    const YAML::Node n = kv.second;
    PushRegionDef& d = c.regions[idx - 1];
    d.defined = true;
    const std::string plane = yaml::get<std::string>(n, "plane", path, f);
    if (plane != "sagittal" && plane != "coronal") {
      throw ConfigError(path, f + ".plane", "must be sagittal or coronal");
    }
    d.sagittal = plane == "sagittal";
    if (!n["from"]) throw ConfigError(path, f + ".from", "is missing");
    d.default_from_deg = from_name_to_deg(n["from"], path, f + ".from");
    if (n["left"] || n["right"]) {
      d.sided = true;
      for (const char* side : {"left", "right"}) {
        const YAML::Node s = n[side];
        const std::string fs = f + "." + side;
        if (!s) throw ConfigError(path, fs, "is missing (a sided region needs left and right)");
        const std::string body = yaml::get<std::string>(s, "body", path, fs);
        const auto p = vec3(s["point"], path, fs + ".point");
        if (std::string(side) == "left") {
          d.body_left = body;
          d.p_left_B = p;
        } else {
          d.body_right = body;
          d.p_right_B = p;
        }
      }
    } else {
      d.body_left = d.body_right = yaml::get<std::string>(n, "body", path, f);
      d.p_left_B = d.p_right_B = vec3(n["point"], path, f + ".point");
    }
  }
  return c;
}

}  // namespace poise::sim
