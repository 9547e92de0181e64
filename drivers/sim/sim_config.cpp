#include "drivers/sim/sim_config.hpp"

#include <cmath>
#include <filesystem>

#include "rt/yaml_fields.hpp"

namespace poise::sim {
namespace {

using yaml::Fields;

double from_name_to_deg(const Fields& n) {
  const auto s = n.value<std::string>();
  if (s == "front") return 0.0;
  if (s == "left") return 90.0;
  if (s == "back") return 180.0;
  if (s == "right") return 270.0;
  try {
    return n.node().as<double>();
  } catch (const YAML::Exception&) {
    n.fail("", "must be front, back, left, right or an angle in degrees");
  }
}

std::array<double, 3> vec3(const Fields& n, const char* key) {
  if (!n.has(key) || !n.at(key).node().IsSequence() || n.at(key).size() != 3) {
    n.fail(key, "must be [x, y, z]");
  }
  const Fields p = n.at(key);
  return {p[0].value<double>(), p[1].value<double>(), p[2].value<double>()};
}

void load_axis(const Fields& n, ImuAxisParams& a) {
  if (!n.defined()) return;
  n.known({"lsb", "range", "noise_sigma", "bias_sigma", "scale_sigma", "bandwidth_hz"});
  n.opt("lsb", a.lsb);
  n.opt("range", a.range);
  n.opt("noise_sigma", a.noise_sigma);
  n.opt("bias_sigma", a.bias_sigma);
  n.opt("scale_sigma", a.scale_sigma);
  n.opt("bandwidth_hz", a.bandwidth_hz);
  if (!(a.range > 0)) n.fail("range", "must be positive");
  if (a.lsb < 0 || a.noise_sigma < 0 || a.bias_sigma < 0 || a.scale_sigma < 0 ||
      a.bandwidth_hz < 0) {
    n.fail("", "lsb, noise, bias, scale and bandwidth must not be negative");
  }
}

PushPreset load_preset(const Fields& n) {
  if (!n.defined()) n.fail("", "is missing");
  n.known({"sagittal_Nm", "coronal_Nm", "duration_s"});
  PushPreset p;
  p.sagittal_Nm = n.positive("sagittal_Nm");
  p.coronal_Nm = n.positive("coronal_Nm");
  p.duration_s = n.positive("duration_s");
  return p;
}

// Positive, whether it came from the file or is the default.
void require_positive(const Fields& n, const char* key, double v) {
  if (!(v > 0)) n.fail(key, "must be positive");
}

}  // namespace

SimConfig load_sim_config(const std::string& path) {
  const Fields root = Fields::load(path);
  // A typo must not silently keep a default: every section names its keys.
  root.known({"robot", "mode", "seed", "settle_s", "realtime_max_catchup_s", "physics", "servo",
              "current", "sensing_chain", "imu", "ground_truth", "pushes", "as_built"});
  SimConfig c;
  c.file = path;
  c.robot = load_robot_yaml(root.file_path("robot"));
  const RobotYaml& r = c.robot;

  root.opt("seed", c.seed);
  const std::string mode = root.choice("mode", {"lockstep", "realtime"}, "lockstep");
  c.mode = mode == "realtime" ? SimMode::kRealTime : SimMode::kLockstep;
  root.opt("settle_s", c.settle_s);
  root.opt("realtime_max_catchup_s", c.realtime_max_catchup_s);
  if (c.settle_s < 0) root.fail("settle_s", "must not be negative");
  require_positive(root, "realtime_max_catchup_s", c.realtime_max_catchup_s);

  if (const Fields n = root.at("physics"); n.defined()) {
    SimPhysics& p = c.physics;
    n.known({"timestep_s", "servo_substeps", "foot_friction", "contact_solref",
             "joint_armature_kgm2", "joint_frictionloss_Nm", "joint_damping_Nms"});
    n.opt("timestep_s", p.timestep_s);
    n.opt("servo_substeps", p.servo_substeps);
    n.opt("foot_friction", p.foot_friction);
    if (n.has("contact_solref")) {
      const Fields s = n.at("contact_solref");
      if (!s.node().IsSequence() || s.size() != 2) s.fail("", "must be [timeconst_s, dampratio]");
      p.contact_solref = {s[0].value<double>(), s[1].value<double>()};
    }
    n.opt("joint_armature_kgm2", p.joint_armature_kgm2);
    n.opt("joint_frictionloss_Nm", p.joint_frictionloss_Nm);
    n.opt("joint_damping_Nms", p.joint_damping_Nms);
    require_positive(n, "timestep_s", p.timestep_s);
    if (p.timestep_s > 0.005) n.fail("timestep_s", "must be <= 0.005 s");
    if (p.servo_substeps < 1 || p.servo_substeps > 20) n.fail("servo_substeps", "must be in 1..20");
    require_positive(n, "foot_friction", p.foot_friction);
    if (p.joint_armature_kgm2 < 0 || p.joint_frictionloss_Nm < 0 || p.joint_damping_Nms < 0) {
      n.fail("", "armature, friction loss and damping must be >= 0");
    }
  }

  // The servo's own pulse mapping is the nominal one from the robot YAML.
  c.servo.neutral_us = r.neutral_us;
  c.servo.us_per_rad = r.us_per_rad;
  const Fields sv = root.at("servo");
  sv.known({"stall_torque_Nm", "noload_speed_radps", "full_duty_error_rad", "deadband_us",
            "derivative_s", "backlash_rad", "gear_friction_Nm", "friction_speed_radps",
            "rotor_inertia_kgm2"});
  sv.opt("stall_torque_Nm", c.servo.stall_torque_Nm);
  sv.opt("noload_speed_radps", c.servo.noload_speed_radps);
  sv.opt("full_duty_error_rad", c.servo.full_duty_error_rad);
  sv.opt("deadband_us", c.servo.deadband_us);
  sv.opt("derivative_s", c.servo.derivative_s);
  sv.opt("backlash_rad", c.servo.backlash_rad);
  sv.opt("gear_friction_Nm", c.servo.gear_friction_Nm);
  sv.opt("friction_speed_radps", c.servo.friction_speed_radps);
  // The rotor is the joint's armature (the rotor reflected through the gears), unless given.
  c.servo.rotor_inertia_kgm2 = c.physics.joint_armature_kgm2;
  sv.opt("rotor_inertia_kgm2", c.servo.rotor_inertia_kgm2);
  if (c.servo.rotor_inertia_kgm2 < 0) sv.fail("rotor_inertia_kgm2", "must be >= 0");
  require_positive(sv, "stall_torque_Nm", c.servo.stall_torque_Nm);
  require_positive(sv, "noload_speed_radps", c.servo.noload_speed_radps);
  require_positive(sv, "full_duty_error_rad", c.servo.full_duty_error_rad);
  if (c.servo.deadband_us < 0 || c.servo.backlash_rad < 0 || c.servo.gear_friction_Nm < 0 ||
      c.servo.derivative_s < 0) {
    sv.fail("", "deadband_us, derivative_s, backlash_rad, gear_friction_Nm must be >= 0");
  }
  require_positive(sv, "friction_speed_radps", c.servo.friction_speed_radps);

  c.current.idle_A = r.idle_A;
  c.current.torque_constant_Nm_per_A = r.torque_constant_Nm_per_A;
  const Fields cur = root.at("current");
  cur.known({"noload_A", "noload_full_speed_radps"});
  cur.opt("noload_A", c.current.noload_A);
  cur.opt("noload_full_speed_radps", c.current.noload_full_speed_radps);
  require_positive(cur, "noload_full_speed_radps", c.current.noload_full_speed_radps);

  SensingChainParams& ch = c.chain;
  ch.shunt_ohm = r.shunt_ohm;
  ch.gain_V_per_V = r.gain_V_per_V;
  ch.adc_vref_V = r.vref_V;
  ch.adc_bits = r.adc_bits;
  ch.filter_R_ohm = 1000.0;
  ch.filter_C_F = r.filter_tau_s / ch.filter_R_ohm;
  const Fields sc = root.at("sensing_chain");
  sc.known({"filter_R_ohm", "filter_C_F", "adc_noise_V", "pwm_hz", "full_duty_A", "min_duty",
            "amp_vmax_V", "adc_oversample"});
  sc.opt("filter_R_ohm", ch.filter_R_ohm);
  sc.opt("filter_C_F", ch.filter_C_F);
  sc.opt("adc_noise_V", ch.adc_noise_V);
  sc.opt("pwm_hz", ch.pwm_hz);
  sc.opt("full_duty_A", ch.full_duty_A);
  sc.opt("min_duty", ch.min_duty);
  sc.opt("amp_vmax_V", ch.amp_vmax_V);
  if (sc.has("adc_oversample")) ch.adc_oversample = sc.integer("adc_oversample", 1, 64);
  require_positive(sc, "filter_R_ohm", ch.filter_R_ohm);
  require_positive(sc, "filter_C_F", ch.filter_C_F);
  require_positive(sc, "pwm_hz", ch.pwm_hz);
  require_positive(sc, "full_duty_A", ch.full_duty_A);
  require_positive(sc, "amp_vmax_V", ch.amp_vmax_V);
  if (!(ch.min_duty > 0 && ch.min_duty <= 1)) sc.fail("min_duty", "must be in (0, 1]");
  if (ch.adc_noise_V < 0) sc.fail("adc_noise_V", "must be >= 0");

  const Fields imu = root.at("imu");
  imu.known({"gyro", "accel"});
  load_axis(imu.at("gyro"), c.imu.gyro);
  load_axis(imu.at("accel"), c.imu.accel);

  c.as_built.idle_A.fill(-1.0);
  if (const Fields n = root.at("as_built"); n.defined()) {
    n.known({"imu_mount_rpy_rad", "current_channels", "reversed_servos"});
    if (n.has("reversed_servos")) {
      const Fields rs = n.list("reversed_servos");
      for (size_t k = 0; k < rs.size(); ++k) {
        const auto name = rs[k].value<std::string>();
        const int j = r.joint_index(name);
        if (j < 0) rs[k].fail("", "no joint named " + name);
        c.as_built.reversed_joints.push_back(j);
      }
    }
    if (n.has("imu_mount_rpy_rad")) {
      c.as_built.imu_mount_rpy_rad = vec3(n, "imu_mount_rpy_rad");
      for (int i = 0; i < 3; ++i) {
        if (!(std::abs(c.as_built.imu_mount_rpy_rad[static_cast<size_t>(i)]) <= 3.2)) {
          n.at("imu_mount_rpy_rad")[static_cast<size_t>(i)].fail("", "must be within [-pi, pi] rad");
        }
      }
    }
    if (n.has("current_channels")) {
      const Fields list = n.list("current_channels");
      const int n_ch = static_cast<int>(r.channel_joint.size());
      for (size_t k = 0; k < list.size(); ++k) {
        const Fields e = list[k];
        e.known({"channel", "offset_V", "torque_constant_Nm_per_A", "idle_A"});
        const auto i = static_cast<size_t>(e.integer("channel", 0, n_ch - 1));
        c.as_built.offset_V[i] = e.number("offset_V", -1.0, 1.0, 0.0);
        c.as_built.torque_constant_Nm_per_A[i] = e.number("torque_constant_Nm_per_A", 1e-3, 100, 0.0);
        c.as_built.idle_A[i] = e.number("idle_A", 0, 10, -1.0);
      }
    }
  }

  if (const Fields n = root.at("ground_truth"); n.defined()) {
    n.known({"fall_tilt_deg", "fall_height_frac", "unstable_speed"});
    n.opt("fall_tilt_deg", c.fall_tilt_deg);
    n.opt("fall_height_frac", c.fall_height_frac);
    n.opt("unstable_speed", c.unstable_speed);
    require_positive(n, "fall_tilt_deg", c.fall_tilt_deg);
    require_positive(n, "unstable_speed", c.unstable_speed);
  }

  const Fields pushes = root.map("pushes");
  pushes.known({"duration_s", "shape", "presets", "regions"});
  pushes.opt("duration_s", c.push_duration_s);
  require_positive(pushes, "duration_s", c.push_duration_s);
  const std::string shape = pushes.choice("shape", {"halfsine", "rect"}, "halfsine");
  c.push_shape = shape == "rect" ? PushShape::kRect : PushShape::kHalfSine;
  const Fields presets = pushes.map("presets");
  presets.known({"soft", "medium"});
  c.soft = load_preset(presets.at("soft"));
  c.medium = load_preset(presets.at("medium"));

  pushes.map("regions").each([&](const std::string& name, const Fields& n) {
    int idx = 0;
    for (int k = 1; k <= kPushRegions; ++k) {
      if (name == push_region_name(k)) idx = k;
    }
    if (idx == 0) n.fail("", "is not a region (R1 .. R10)");
    PushRegionDef& d = c.regions[idx - 1];
    n.known({"plane", "from", "body", "point", "left", "right"});
    d.defined = true;
    d.sagittal = n.choice("plane", {"sagittal", "coronal"}) == "sagittal";
    if (!n.has("from")) n.fail("from", "is missing");
    d.default_from_deg = from_name_to_deg(n.at("from"));
    if (n.has("left") || n.has("right")) {
      d.sided = true;
      for (const char* side : {"left", "right"}) {
        if (!n.has(side)) n.fail(side, "is missing (a sided region needs left and right)");
        const Fields s = n.at(side);
        s.known({"body", "point"});
        const auto body = s.get<std::string>("body");
        const auto p = vec3(s, "point");
        if (std::string(side) == "left") {
          d.body_left = body;
          d.p_left_B = p;
        } else {
          d.body_right = body;
          d.p_right_B = p;
        }
      }
    } else {
      d.body_left = d.body_right = n.get<std::string>("body");
      d.p_left_B = d.p_right_B = vec3(n, "point");
    }
  });
  return c;
}

}  // namespace poise::sim
