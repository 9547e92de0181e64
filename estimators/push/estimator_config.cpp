#include "estimators/push/estimator_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "estimators/model/robot_model.hpp"
#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::est {
namespace {

namespace fs = std::filesystem;

using yaml::Fields;

constexpr double kBig = 1e9;

// The magnitude regression's rows: one per region, kMagnitudeInputs numbers each.
TrainedParams::MagnitudeRows read_magnitude_rows(const Fields& m) {
  if (!m.node().IsSequence() || m.size() != 10) m.fail("", "must list 10 regions");
  TrainedParams::MagnitudeRows rows{};
  for (std::size_t r = 0; r < 10; ++r) {
    const Fields row = m[r];
    if (!row.node().IsSequence() || row.size() != kMagnitudeInputs)
      row.fail("", "must be a list of " + std::to_string(kMagnitudeInputs) +
                       " numbers (an older file: retrain with poise-campaign --train)");
    for (std::size_t k = 0; k < kMagnitudeInputs; ++k) rows[r][k] = row[k].finite();
  }
  return rows;
}

void emit_magnitude_rows(YAML::Emitter& e, const TrainedParams::MagnitudeRows& rows) {
  e << YAML::BeginSeq;
  for (const auto& row : rows) e << YAML::Flow << std::vector<double>(row.begin(), row.end());
  e << YAML::EndSeq;
}

// The estimator's view of the robot model: the current channels' joints, their nominal
// calibration, and each channel's role (the model's leg-joint ordering).
void robot_part(const model::RobotModel& m, EstimatorConfig& cfg) {
  const model::CurrentSenseCalibration& cs = m.current_sense;
  ChannelCalibration nominal;
  nominal.adc_bits = cs.adc_bits;
  nominal.vref_V = cs.vref_V;
  nominal.gain_V_per_V = cs.gain_V_per_V;
  nominal.shunt_ohm = cs.shunt_ohm;
  nominal.filter_tau_s = cs.filter_tau_s;
  nominal.torque_constant_Nm_per_A = cs.torque_constant_Nm_per_A;
  nominal.idle_A = cs.idle_A;
  // At most kMaxCurrentChannels, listed as 0, 1, ... (the board's order): checked by the model.
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) cfg.R_IS[static_cast<size_t>(3 * r + k)] = m.R_IS(r, k);
  cfg.current.n_channels = static_cast<int>(m.current_channels.size());
  for (auto& row : cfg.leg_channel) row.fill(-1);
  cfg.waist_channel = -1;
  for (int c = 0; c < cfg.current.n_channels; ++c) {
    const int j = m.current_channels[static_cast<size_t>(c)].joint;
    const model::Joint& J = m.joints[static_cast<size_t>(j)];
    cfg.channel_joint[c] = j;
    cfg.channel_short[c] = J.short_name;
    // The robot's measured calibration where it has one (offset, K, idle: the model carries the
    // nominal values until then); the estimator YAML below may still override a channel.
    const model::CurrentChannel& mc = m.current_channels[static_cast<size_t>(c)];
    cfg.current.cal[c] = nominal;
    cfg.current.cal[c].offset_counts = mc.offset_counts;
    cfg.current.cal[c].torque_constant_Nm_per_A = mc.torque_constant_Nm_per_A;
    cfg.current.cal[c].idle_A = mc.idle_A;
    if (J.leg >= 0) {
      cfg.leg_channel[J.leg][J.leg_joint] = c;
    } else if (J.name.find("waist") != std::string::npos) {
      cfg.waist_channel = c;
    }
  }
}

uint32_t plane_mask(const Fields& planes, const char* key, const EstimatorConfig& cfg) {
  const Fields list = planes.at(key);
  if (!list.node().IsSequence()) planes.fail(key, "must be a list of short names");
  uint32_t mask = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto s = list[i].value<std::string>();
    int found = -1;
    for (int c = 0; c < cfg.current.n_channels; ++c)
      if (cfg.channel_short[c] == s) found = c;
    if (found < 0) list[i].fail("", "no current channel for joint '" + s + "'");
    mask |= 1u << found;
  }
  return mask;
}

}  // namespace

EstimatorConfig load_estimator_config(const std::string& path, bool require_trained,
                                      const std::string& trained_file) {
  EstimatorConfig cfg;
  cfg.file = path;
  const Fields root = Fields::load(path);
  cfg.robot_yaml = root.file_path("robot");
  robot_part(model::load_robot_model(cfg.robot_yaml), cfg);

  const Fields cur = root.map("current");
  cfg.current.undo_filter_lag = cur.get<bool>("undo_filter_lag");
  cfg.current.lag_smoothing_s = cur.number("lag_smoothing_s", 1e-4, 1.0);
  cfg.current.saturation_margin_counts = cur.integer("saturation_margin_counts", 0, 100, 0);
  cfg.max_current_age_s = cur.number("max_age_s", 1e-4, 10);
  // A board other than the robot YAML's nominal one (every channel), then per channel.
  const auto override_cal = [](const Fields& e, ChannelCalibration& k) {
    k.offset_counts = e.number("offset_counts", -1000, 1000, k.offset_counts);
    k.gain_V_per_V = e.number("gain_V_per_V", 0.1, 1e4, k.gain_V_per_V);
    k.shunt_ohm = e.number("shunt_ohm", 1e-4, 10, k.shunt_ohm);
    k.vref_V = e.number("vref_V", 0.5, 50, k.vref_V);
    k.adc_bits = e.integer("adc_bits", 8, 16, k.adc_bits);
    k.filter_tau_s = e.number("filter_tau_s", 0, 10, k.filter_tau_s);
    k.idle_A = e.number("idle_A", 0, 10, k.idle_A);
  };
  if (cur.has("board")) {
    const Fields b = cur.map("board");
    b.known({"offset_counts", "gain_V_per_V", "shunt_ohm", "vref_V", "adc_bits", "filter_tau_s",
             "idle_A"});
    for (int c = 0; c < cfg.current.n_channels; ++c) override_cal(b, cfg.current.cal[c]);
  }
  if (cur.has("calibration")) {
    const Fields cal = cur.list("calibration");
    for (std::size_t i = 0; i < cal.size(); ++i) {
      const Fields e = cal[i];
      override_cal(e, cfg.current.cal[e.integer("channel", 0, cfg.current.n_channels - 1)]);
    }
  }
  if (cfg.current.undo_filter_lag)
    for (int c = 0; c < cfg.current.n_channels; ++c)
      if (cfg.current.cal[c].filter_tau_s > 0 &&
          cfg.current.cal[c].filter_tau_s < cfg.current.lag_smoothing_s)
        cur.fail("lag_smoothing_s", "longer than channel " + std::to_string(c) +
                                        "'s filter_tau_s: the "
                                        "lead-lag would add lag instead of removing it");

  const Fields bl = root.map("baseline");
  cfg.baseline.n = cfg.current.n_channels;
  cfg.baseline.learn_s = bl.number("learn_s", 0.01, 60);
  cfg.baseline.track_tau_s = bl.number("track_tau_s", 0.1, 3600);
  bl.known({"learn_s", "track_tau_s", "relearn"});
  if (bl.has("relearn")) {
    const Fields rl = bl.map("relearn");
    rl.known({"enabled", "after_move_rad", "at_pose_rad", "still_s", "still_radps", "learn_s",
              "steady_Nm", "max_shift_Nm"});
    BaselineRelearnConfig& r = cfg.relearn;
    r.enabled = rl.get<bool>("enabled", true);
    r.after_move_rad = rl.number("after_move_rad", 1e-3, 3.2, r.after_move_rad);
    r.at_pose_rad = rl.number("at_pose_rad", 1e-4, 1.0, r.at_pose_rad);
    if (r.at_pose_rad >= r.after_move_rad)
      rl.fail("at_pose_rad", "must be below baseline.relearn.after_move_rad (back at the pose "
                             "must be nearer than moved away from it)");
    r.still_s = rl.number("still_s", 0, 60, r.still_s);
    r.still_radps = rl.number("still_radps", 1e-4, 10, r.still_radps);
    r.learn_s = rl.number("learn_s", 0.01, 60, r.learn_s);
    r.steady_Nm = rl.number("steady_Nm", 1e-4, 10, r.steady_Nm);
    r.max_shift_Nm = rl.number("max_shift_Nm", 1e-3, 100, r.max_shift_Nm);
  }

  const Fields pl = root.map("planes");
  cfg.sagittal_mask = plane_mask(pl, "sagittal", cfg);
  cfg.coronal_mask = plane_mask(pl, "coronal", cfg);

  const Fields imu = root.map("imu");
  cfg.pitch_axis = imu.integer("pitch_axis", 0, 2, 1);
  cfg.roll_axis = imu.integer("roll_axis", 0, 2, 0);
  cfg.pitch_sign = imu.number("pitch_sign", -1, 1);
  cfg.roll_sign = imu.number("roll_sign", -1, 1);
  if (std::abs(cfg.pitch_sign) != 1.0 || std::abs(cfg.roll_sign) != 1.0)
    imu.fail("pitch_sign/roll_sign", "must be +1 or -1");
  cfg.max_imu_age_s = imu.number("max_age_s", 1e-4, 10);
  cfg.tilt_tau_s = imu.number("tilt_tau_s", 0.01, 100);

  const Fields d = root.map("detector");
  cfg.onset_Nm = d.number("onset_Nm", 0, 100);
  cfg.onset_rate_Nmps = d.number("onset_rate_Nmps", 0, 1e4);
  cfg.onset_samples = d.integer("onset_samples", 1, 1000, 3);
  cfg.end_Nm = d.number("end_Nm", 0, 100);
  cfg.end_s = d.number("end_s", 0, 10);
  cfg.classify_s = d.number("classify_s", 0, 2);
  cfg.rate_smoothing_s = d.number("rate_smoothing_s", 1e-4, 1);
  const std::string det_kind = d.choice("kind", {"lead_lag", "ramp_fit"}, "lead_lag");
  cfg.onset_detector = det_kind == "ramp_fit" ? OnsetDetector::kRampFit : OnsetDetector::kLeadLag;
  if (cfg.onset_detector == OnsetDetector::kLeadLag && cfg.end_Nm > cfg.onset_Nm)
    d.fail("end_Nm", "must not exceed detector.onset_Nm");
  if (d.has("ramp")) {
    const Fields r = d.map("ramp");
    cfg.ramp_window_samples = r.integer("window_samples", 1, kMaxRampSamples - 1, 10);
    cfg.ramp_reference_samples = r.integer("reference_samples", 1, kMaxRampSamples - 1, 20);
    if (cfg.ramp_window_samples + cfg.ramp_reference_samples > kMaxRampSamples)
      r.fail("reference_samples",
             "window + reference must be at most " + std::to_string(kMaxRampSamples));
    cfg.ramp_sample_period_s = r.number("sample_period_s", 1e-5, 1.0, 0.001);
    cfg.onset_roll_Nm = r.number("onset_roll_Nm", 0, 100, cfg.onset_roll_Nm);
  } else if (cfg.onset_detector == OnsetDetector::kRampFit) {
    d.fail("ramp", "missing (needed for kind: ramp_fit)");
  }

  if (root.has("own_motion")) {
    const Fields om = root.map("own_motion");
    om.known({"enabled", "tracking_lag_s", "mechanical_lag_s", "noload_A",
              "noload_full_speed_radps", "max_torque_Nm"});
    OwnMotionConfig& o = cfg.own_motion;
    o.enabled = om.get<bool>("enabled", true);
    o.tracking_lag_s = om.number("tracking_lag_s", 0, 1, o.tracking_lag_s);
    o.mechanical_lag_s = om.number("mechanical_lag_s", 0, 1, o.mechanical_lag_s);
    o.noload_A = om.number("noload_A", 0, 10, o.noload_A);
    o.noload_full_speed_radps =
        om.number("noload_full_speed_radps", 1e-3, 100, o.noload_full_speed_radps);
    o.max_torque_Nm = om.number("max_torque_Nm", 1e-3, 1000, o.max_torque_Nm);
  }

  const Fields m = root.map("magnitude");
  cfg.soft_max_Nm = m.number("soft_max_Nm", 0, 100);
  cfg.medium_max_Nm = m.number("medium_max_Nm", 0, 100);
  if (cfg.medium_max_Nm <= cfg.soft_max_Nm)
    m.fail("medium_max_Nm", "must exceed magnitude.soft_max_Nm");

  const Fields np = root.map("not_a_push");
  cfg.fall_tilt_rad = np.number("fall_tilt_rad", 0.01, 3.2);
  cfg.fall_rate_radps = np.number("fall_rate_radps", 0.01, 100);
  cfg.slip_roll_Nm = np.number("slip_roll_Nm", 0, 100);
  cfg.slip_gyro_radps = np.number("slip_gyro_radps", 0, 100);
  cfg.off_centre_share = np.number("off_centre_share", 0.5, 1.0);
  cfg.rebound_fraction = np.number("rebound_fraction", 0, 10, cfg.rebound_fraction);
  cfg.settled_radps = np.number("settled_radps", 0, 100, cfg.settled_radps);
  cfg.settled_s = np.number("settled_s", 0, 100, cfg.settled_s);
  cfg.rebound_max_s = np.number("rebound_max_s", 0, 1000, cfg.rebound_max_s);

  const Fields io = root.map("imu_only");
  cfg.imu_gyro_radps = io.number("gyro_radps", 0, 100);
  cfg.imu_accel_mps2 = io.number("accel_mps2", 0, 1000);
  cfg.imu_samples = io.integer("samples", 1, 1000, 3);
  cfg.imu_alpha_smoothing_s =
      io.number("alpha_smoothing_s", 1e-4, 1.0, cfg.imu_alpha_smoothing_s);
  cfg.imu_height_window_s = io.number("height_window_s", 1e-3, 1.0, cfg.imu_height_window_s);
  cfg.imu_plane_sum_scale = io.number("plane_sum_scale", 1e-3, 100, cfg.imu_plane_sum_scale);

  const Fields cl = root.map("classifier");
  const std::string kind = cl.choice("kind", {"rules", "lda", "logistic"});
  cfg.classifier = kind == "lda"        ? ClassifierKind::kLda
                   : kind == "logistic" ? ClassifierKind::kLogistic
                                        : ClassifierKind::kRules;
  const bool trained_kind = cfg.classifier != ClassifierKind::kRules;
  if (cl.has("training")) {
    const Fields t = cl.at("training");
    TrainingParams& tp = cfg.training;
    tp.lda_shrinkage = t.number("lda_shrinkage", 0, 1, tp.lda_shrinkage);
    tp.logistic_l2 = t.number("logistic_l2", 0, 100, tp.logistic_l2);
    tp.logistic_iterations = t.integer("logistic_iterations", 1, 1000000, tp.logistic_iterations);
    tp.logistic_step = t.number("logistic_step", 1e-6, 10, tp.logistic_step);
    tp.magnitude_ridge = t.number("magnitude_ridge", 0, 1e6, tp.magnitude_ridge);
  }
  if (cl.has("rules")) {
    const Fields r = cl.at("rules");
    RuleParams& p = cfg.rules;
    p.coronal_ratio = r.number("coronal_ratio", 0, kBig, p.coronal_ratio);
    p.one_leg_ratio = r.number("one_leg_ratio", 1, kBig, p.one_leg_ratio);
    p.thigh_hip_ratio = r.number("thigh_hip_ratio", 0, kBig, p.thigh_hip_ratio);
    p.pelvis_hip_ratio = r.number("pelvis_hip_ratio", 0, kBig, p.pelvis_hip_ratio);
    p.side_ratio = r.number("side_ratio", 1, kBig, p.side_ratio);
    p.yaw_side_ratio = r.number("yaw_side_ratio", 0, kBig, p.yaw_side_ratio);
    p.knee_roll_ratio = r.number("knee_roll_ratio", 0, kBig, p.knee_roll_ratio);
  }
  if (cl.has("trained_file") || !trained_file.empty()) {
    cfg.trained_file = trained_file.empty() ? cl.file_path("trained_file") : trained_file;
    if (fs::exists(cfg.trained_file)) {
      cfg.trained = load_trained_params(cfg.trained_file);
      if (trained_kind && cfg.trained.method != kind) {
        if (require_trained)
          cl.fail("kind", "'" + kind + "' but " + cfg.trained_file + " was trained as '" +
                              cfg.trained.method + "' (retrain: poise-campaign --train)");
        cfg.trained = TrainedParams{};  // retraining by another method: start from nothing
      }
      // The weights are for one feature layout (push_features.hpp) over this robot's channels:
      // any other count would name no region for any push, so it is refused, not run.
      const int n_features = PushFeatures::size(cfg.current.n_channels);
      if (trained_kind && !cfg.trained.classes.empty() && cfg.trained.n_features != n_features) {
        if (require_trained)
          throw ConfigError(cfg.trained_file, "n_features",
                            std::to_string(cfg.trained.n_features) + ", but " +
                                std::to_string(cfg.current.n_channels) + " channels give " +
                                std::to_string(n_features) +
                                " features (retrain: poise-campaign --train)");
        // Retraining after the features changed: the tuned thresholds stand, the weights go.
        cfg.trained.n_features = 0;
        cfg.trained.classes.clear();
        cfg.trained.w.clear();
        cfg.trained.b.clear();
        cfg.trained.feature_mean.clear();
        cfg.trained.feature_scale.clear();
      }
      if (cfg.trained.onset_Nm > 0) {
        cfg.onset_Nm = cfg.trained.onset_Nm;
        // The lead-lag's onset and end are on one statistic; the ramp fit's are not.
        if (cfg.onset_detector == OnsetDetector::kLeadLag)
          cfg.end_Nm = std::min(cfg.end_Nm, 0.5 * cfg.onset_Nm);
      }
      if (cfg.trained.onset_roll_Nm > 0) cfg.onset_roll_Nm = cfg.trained.onset_roll_Nm;
      if (cfg.onset_detector == OnsetDetector::kRampFit) {
        cfg.n_onset_directions = static_cast<int>(cfg.trained.onset_directions.size());
        for (int k = 0; k < cfg.n_onset_directions; ++k)
          cfg.onset_direction[static_cast<std::size_t>(k)] =
              cfg.trained.onset_directions[static_cast<std::size_t>(k)];
      }
      if (cfg.trained.imu_gyro_radps > 0) cfg.imu_gyro_radps = cfg.trained.imu_gyro_radps;
      if (cfg.trained.imu_accel_mps2 > 0) cfg.imu_accel_mps2 = cfg.trained.imu_accel_mps2;
    } else if (trained_kind && require_trained) {
      cl.fail("trained_file",
              "'" + cfg.trained_file + "' not found (train it: poise-campaign --train)");
    }
  } else if (trained_kind) {
    cl.fail("trained_file", "missing (needed for kind: " + kind + ")");
  }
  return cfg;
}

TrainedParams load_trained_params(const std::string& path) {
  const Fields root = Fields::load(path);
  TrainedParams p;
  p.n_features = root.integer("n_features", 1, 1000, 0);
  if (root.has("method")) p.method = root.choice("method", {"lda", "logistic"});
  const auto nf = static_cast<std::size_t>(p.n_features);
  p.feature_mean = root.numbers("feature_mean", nf);
  p.feature_scale = root.numbers("feature_scale", nf);
  for (std::size_t i = 0; i < nf; ++i)
    if (p.feature_scale[i] <= 0)
      throw ConfigError(path, yaml::item("feature_scale", i), "must be > 0");
  if (root.has("magnitude")) p.magnitude = read_magnitude_rows(root.at("magnitude"));
  if (root.has("magnitude_by_controller")) {
    const Fields list = root.list("magnitude_by_controller");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const Fields e = list[k];
      e.known({"controller", "magnitude"});
      TrainedParams::ControllerMagnitude c;
      c.controller = e.get<std::string>("controller");
      for (const TrainedParams::ControllerMagnitude& other : p.magnitude_by_controller)
        if (other.controller == c.controller) e.fail("controller", "'" + c.controller + "' listed twice");
      c.magnitude = read_magnitude_rows(e.at("magnitude"));
      p.magnitude_by_controller.push_back(std::move(c));
    }
  }
  if (root.has("onset_directions")) {
    const Fields list = root.list("onset_directions");
    if (list.size() > static_cast<std::size_t>(kMaxOnsetDirections))
      list.fail("", "more than " + std::to_string(kMaxOnsetDirections) + " directions");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const Fields e = list[k];
      e.known({"region", "onset_Nm", "w"});
      OnsetDirection d;
      d.region = e.integer("region", 1, 10, 0);
      d.onset_Nm = e.number("onset_Nm", 0, 100, 0);
      const std::size_t nw = e.list("w").size();
      if (nw == 0 || nw > static_cast<std::size_t>(kMaxCurrentChannels))
        e.fail("w", "needs 1 to " + std::to_string(kMaxCurrentChannels) + " channel weights");
      const std::vector<double> w = e.numbers("w", nw);
      double norm2 = 0;
      for (std::size_t c = 0; c < w.size(); ++c) {
        d.w[c] = w[c];
        norm2 += w[c] * w[c];
      }
      if (std::abs(norm2 - 1.0) > 1e-6) e.fail("w", "must be a unit vector");
      p.onset_directions.push_back(d);
    }
  }
  if (root.has("tuned")) {
    const Fields t = root.at("tuned");
    p.onset_Nm = t.number("onset_Nm", 0, 100, 0);
    p.onset_roll_Nm = t.number("onset_roll_Nm", 0, 100, 0);
    p.imu_gyro_radps = t.number("imu_gyro_radps", 0, 100, 0);
    p.imu_accel_mps2 = t.number("imu_accel_mps2", 0, 1000, 0);
  }
  const Fields cls = root.list("classes", 2);
  for (std::size_t k = 0; k < cls.size(); ++k) {
    p.classes.push_back(cls[k].integer("region", 1, 10, 0));
    p.w.push_back(cls[k].numbers("w", nf));
    p.b.push_back(cls[k].number("b", -kBig, kBig));
  }
  return p;
}

void save_trained_params(const std::string& path, const TrainedParams& p,
                         const std::string& comment) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  e << YAML::Key << "method" << YAML::Value << p.method;
  e << YAML::Key << "n_features" << YAML::Value << p.n_features;
  e << YAML::Key << "feature_mean" << YAML::Value << YAML::Flow << p.feature_mean;
  e << YAML::Key << "feature_scale" << YAML::Value << YAML::Flow << p.feature_scale;
  e << YAML::Key << "magnitude" << YAML::Value;
  emit_magnitude_rows(e, p.magnitude);
  if (!p.magnitude_by_controller.empty()) {
    e << YAML::Key << "magnitude_by_controller" << YAML::Value << YAML::BeginSeq;
    for (const TrainedParams::ControllerMagnitude& c : p.magnitude_by_controller) {
      e << YAML::BeginMap << YAML::Key << "controller" << YAML::Value << c.controller;
      e << YAML::Key << "magnitude" << YAML::Value;
      emit_magnitude_rows(e, c.magnitude);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  if (!p.onset_directions.empty()) {
    e << YAML::Key << "onset_directions" << YAML::Value << YAML::BeginSeq;
    for (const OnsetDirection& d : p.onset_directions) {
      std::vector<double> w(d.w.begin(), d.w.end());
      while (!w.empty() && w.back() == 0.0) w.pop_back();
      e << YAML::BeginMap << YAML::Key << "region" << YAML::Value << d.region;
      e << YAML::Key << "onset_Nm" << YAML::Value << d.onset_Nm;
      e << YAML::Key << "w" << YAML::Value << YAML::Flow << w << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::Key << "tuned" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "onset_Nm" << YAML::Value << p.onset_Nm;
  if (p.onset_roll_Nm > 0) e << YAML::Key << "onset_roll_Nm" << YAML::Value << p.onset_roll_Nm;
  e << YAML::Key << "imu_gyro_radps" << YAML::Value << p.imu_gyro_radps;
  e << YAML::Key << "imu_accel_mps2" << YAML::Value << p.imu_accel_mps2 << YAML::EndMap;
  e << YAML::Key << "classes" << YAML::Value << YAML::BeginSeq;
  for (std::size_t k = 0; k < p.classes.size(); ++k) {
    e << YAML::BeginMap << YAML::Key << "region" << YAML::Value << p.classes[k];
    e << YAML::Key << "b" << YAML::Value << p.b[k];
    e << YAML::Key << "w" << YAML::Value << YAML::Flow << p.w[k] << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  std::ofstream out(path);
  if (!out) throw ConfigError(path, "", "cannot write");
  out << "# " << comment << "\n" << e.c_str() << "\n";
  if (!out) throw ConfigError(path, "", "write failed");
}

}  // namespace poise::est
