#include "estimators/push/estimator_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "rt/config_error.hpp"

namespace poise::est {
namespace {

namespace fs = std::filesystem;

YAML::Node load_file(const std::string& path) {
  if (!fs::exists(path)) throw ConfigError(path, "", "file not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", std::string("not valid YAML: ") + e.what());
  }
}

// Typed, range-checked field access: every failure names the file and the dotted field.
class Fields {
 public:
  explicit Fields(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  YAML::Node need(const YAML::Node& n, const std::string& key, const std::string& where) const {
    if (!n.IsMap() || !n[key]) throw ConfigError(file_, dotted(where, key), "missing");
    return n[key];
  }
  double num(const YAML::Node& n, const std::string& key, const std::string& where, double lo,
             double hi, const double* fallback = nullptr) const {
    if (!n.IsMap() || !n[key]) {
      if (fallback != nullptr) return *fallback;
      throw ConfigError(file_, dotted(where, key), "missing");
    }
    double v = 0;
    try {
      v = n[key].as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_, dotted(where, key), "not a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      throw ConfigError(file_, dotted(where, key),
                        "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
    }
    return v;
  }
  double opt(const YAML::Node& n, const std::string& key, const std::string& where, double lo,
             double hi, double fallback) const {
    return num(n, key, where, lo, hi, &fallback);
  }
  int integer(const YAML::Node& n, const std::string& key, const std::string& where, int lo, int hi,
              int fallback) const {
    const double f = static_cast<double>(fallback);
    const double v = num(n, key, where, lo, hi, &f);
    if (v != std::floor(v)) throw ConfigError(file_, dotted(where, key), "must be an integer");
    return static_cast<int>(v);
  }
  std::string str(const YAML::Node& n, const std::string& key, const std::string& where) const {
    const YAML::Node v = need(n, key, where);
    if (!v.IsScalar()) throw ConfigError(file_, dotted(where, key), "must be a string");
    return v.as<std::string>();
  }
  static std::string dotted(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

 private:
  std::string file_;
};

constexpr double kBig = 1e9;

// Leg role of a joint's short name: 0 ankle pitch, 1 ankle roll, 2 knee, 3 hip pitch, 4 hip roll.
bool leg_role(const std::string& short_name, int& leg, int& role) {
  static const std::map<std::string, int> roles{
      {"AL", 0}, {"AR", 1}, {"K", 2}, {"H", 3}, {"LR", 4}};
  if (short_name.size() < 2 || (short_name[0] != 'L' && short_name[0] != 'R')) return false;
  const auto it = roles.find(short_name.substr(1));
  if (it == roles.end()) return false;
  leg = short_name[0] == 'L' ? 0 : 1;
  role = it->second;
  return true;
}

void load_robot_part(const std::string& robot_path, EstimatorConfig& cfg) {
  const Fields f(robot_path);
  const YAML::Node root = load_file(robot_path);
  const YAML::Node joints = f.need(root, "joints", "");
  if (!joints.IsSequence()) throw ConfigError(robot_path, "joints", "must be a list");
  std::map<std::string, std::pair<int, std::string>> by_name;  // name → (index, short)
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const std::string where = "joints[" + std::to_string(j) + "]";
    by_name[f.str(joints[j], "name", where)] = {static_cast<int>(j),
                                                f.str(joints[j], "short", where)};
  }
  const YAML::Node cs = f.need(root, "current_sense", "");
  ChannelCalibration nominal;
  nominal.adc_bits = f.integer(cs, "adc_bits", "current_sense", 8, 16, 10);
  nominal.vref_V = f.num(cs, "vref_V", "current_sense", 0.5, 50);
  nominal.gain_V_per_V = f.num(cs, "gain_V_per_V", "current_sense", 0.1, 1e4);
  nominal.shunt_ohm = f.num(cs, "shunt_ohm", "current_sense", 1e-4, 10);
  nominal.filter_tau_s = f.num(cs, "filter_tau_s", "current_sense", 0, 10);
  nominal.torque_constant_Nm_per_A =
      f.num(cs, "torque_constant_Nm_per_A", "current_sense", 1e-3, 100);
  nominal.idle_A = f.num(cs, "idle_A", "current_sense", 0, 10);
  const YAML::Node ch = f.need(cs, "channels", "current_sense");
  if (!ch.IsSequence() || ch.size() == 0 || ch.size() > kMaxCurrentChannels)
    throw ConfigError(robot_path, "current_sense.channels",
                      "must be a list of 1.." + std::to_string(kMaxCurrentChannels));
  cfg.current.n_channels = static_cast<int>(ch.size());
  for (auto& row : cfg.leg_channel) row.fill(-1);
  cfg.waist_channel = -1;
  for (std::size_t i = 0; i < ch.size(); ++i) {
    const std::string where = "current_sense.channels[" + std::to_string(i) + "]";
    const int c = f.integer(ch[i], "channel", where, 0, kMaxCurrentChannels - 1, -1);
    if (c != static_cast<int>(i))
      throw ConfigError(robot_path, where + ".channel",
                        "channels must be listed in order 0, 1, ...");
    const std::string joint = f.str(ch[i], "joint", where);
    const auto it = by_name.find(joint);
    if (it == by_name.end())
      throw ConfigError(robot_path, where + ".joint", "no joint named '" + joint + "'");
    cfg.channel_joint[i] = it->second.first;
    cfg.channel_short[i] = it->second.second;
    cfg.current.cal[i] = nominal;
    int leg = 0, role = 0;
    if (leg_role(it->second.second, leg, role)) {
      cfg.leg_channel[leg][role] = c;
    } else if (joint.find("waist") != std::string::npos) {
      cfg.waist_channel = c;
    }
  }
}

uint32_t plane_mask(const Fields& f, const YAML::Node& n, const std::string& key,
                    const EstimatorConfig& cfg) {
  const YAML::Node list = f.need(n, key, "planes");
  if (!list.IsSequence())
    throw ConfigError(f.file(), "planes." + key, "must be a list of short names");
  uint32_t mask = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string s = list[i].as<std::string>();
    int found = -1;
    for (int c = 0; c < cfg.current.n_channels; ++c)
      if (cfg.channel_short[c] == s) found = c;
    if (found < 0)
      throw ConfigError(f.file(), "planes." + key + "[" + std::to_string(i) + "]",
                        "no current channel for joint '" + s + "'");
    mask |= 1u << found;
  }
  return mask;
}

}  // namespace

EstimatorConfig load_estimator_config(const std::string& path, bool require_trained) {
  EstimatorConfig cfg;
  cfg.file = path;
  const Fields f(path);
  const YAML::Node root = load_file(path);
  const fs::path dir = fs::path(path).parent_path();
  cfg.robot_yaml = (dir / f.str(root, "robot", "")).lexically_normal().string();
  load_robot_part(cfg.robot_yaml, cfg);

  const YAML::Node cur = f.need(root, "current", "");
  cfg.current.undo_filter_lag = f.need(cur, "undo_filter_lag", "current").as<bool>();
  cfg.current.lag_smoothing_s = f.num(cur, "lag_smoothing_s", "current", 1e-4, 1.0);
  cfg.current.saturation_margin_counts =
      f.integer(cur, "saturation_margin_counts", "current", 0, 100, 0);
  cfg.max_current_age_s = f.num(cur, "max_age_s", "current", 1e-4, 10);
  if (cur["calibration"]) {
    const YAML::Node cal = cur["calibration"];
    if (!cal.IsSequence()) throw ConfigError(path, "current.calibration", "must be a list");
    for (std::size_t i = 0; i < cal.size(); ++i) {
      const std::string where = "current.calibration[" + std::to_string(i) + "]";
      const int c = f.integer(cal[i], "channel", where, 0, cfg.current.n_channels - 1, -1);
      if (c < 0) throw ConfigError(path, where + ".channel", "missing");
      ChannelCalibration& k = cfg.current.cal[c];
      k.offset_counts = f.opt(cal[i], "offset_counts", where, -100, 100, k.offset_counts);
      k.gain_V_per_V = f.opt(cal[i], "gain_V_per_V", where, 0.1, 1e4, k.gain_V_per_V);
      k.shunt_ohm = f.opt(cal[i], "shunt_ohm", where, 1e-4, 10, k.shunt_ohm);
      k.vref_V = f.opt(cal[i], "vref_V", where, 0.5, 50, k.vref_V);
      k.filter_tau_s = f.opt(cal[i], "filter_tau_s", where, 0, 10, k.filter_tau_s);
      k.idle_A = f.opt(cal[i], "idle_A", where, 0, 10, k.idle_A);
    }
  }
  if (cfg.current.undo_filter_lag)
    for (int c = 0; c < cfg.current.n_channels; ++c)
      if (cfg.current.cal[c].filter_tau_s > 0 &&
          cfg.current.cal[c].filter_tau_s < cfg.current.lag_smoothing_s)
        throw ConfigError(path, "current.lag_smoothing_s",
                          "longer than channel " + std::to_string(c) +
                              "'s filter_tau_s: the "
                              "lead-lag would add lag instead of removing it");

  const YAML::Node bl = f.need(root, "baseline", "");
  cfg.baseline.n = cfg.current.n_channels;
  cfg.baseline.learn_s = f.num(bl, "learn_s", "baseline", 0.01, 60);
  cfg.baseline.track_tau_s = f.num(bl, "track_tau_s", "baseline", 0.1, 3600);

  const YAML::Node pl = f.need(root, "planes", "");
  cfg.sagittal_mask = plane_mask(f, pl, "sagittal", cfg);
  cfg.coronal_mask = plane_mask(f, pl, "coronal", cfg);

  const YAML::Node imu = f.need(root, "imu", "");
  cfg.pitch_axis = f.integer(imu, "pitch_axis", "imu", 0, 2, 1);
  cfg.roll_axis = f.integer(imu, "roll_axis", "imu", 0, 2, 0);
  cfg.pitch_sign = f.num(imu, "pitch_sign", "imu", -1, 1);
  cfg.roll_sign = f.num(imu, "roll_sign", "imu", -1, 1);
  if (std::abs(cfg.pitch_sign) != 1.0 || std::abs(cfg.roll_sign) != 1.0)
    throw ConfigError(path, "imu.pitch_sign/roll_sign", "must be +1 or -1");
  cfg.max_imu_age_s = f.num(imu, "max_age_s", "imu", 1e-4, 10);
  cfg.tilt_tau_s = f.num(imu, "tilt_tau_s", "imu", 0.01, 100);

  const YAML::Node d = f.need(root, "detector", "");
  cfg.onset_Nm = f.num(d, "onset_Nm", "detector", 0, 100);
  cfg.onset_rate_Nmps = f.num(d, "onset_rate_Nmps", "detector", 0, 1e4);
  cfg.onset_samples = f.integer(d, "onset_samples", "detector", 1, 1000, 3);
  cfg.end_Nm = f.num(d, "end_Nm", "detector", 0, 100);
  cfg.end_s = f.num(d, "end_s", "detector", 0, 10);
  cfg.classify_s = f.num(d, "classify_s", "detector", 0, 2);
  cfg.rate_smoothing_s = f.num(d, "rate_smoothing_s", "detector", 1e-4, 1);
  if (cfg.end_Nm > cfg.onset_Nm)
    throw ConfigError(path, "detector.end_Nm", "must not exceed detector.onset_Nm");

  const YAML::Node m = f.need(root, "magnitude", "");
  cfg.soft_max_Nm = f.num(m, "soft_max_Nm", "magnitude", 0, 100);
  cfg.medium_max_Nm = f.num(m, "medium_max_Nm", "magnitude", 0, 100);
  if (cfg.medium_max_Nm <= cfg.soft_max_Nm)
    throw ConfigError(path, "magnitude.medium_max_Nm", "must exceed magnitude.soft_max_Nm");

  const YAML::Node np = f.need(root, "not_a_push", "");
  cfg.fall_tilt_rad = f.num(np, "fall_tilt_rad", "not_a_push", 0.01, 3.2);
  cfg.fall_rate_radps = f.num(np, "fall_rate_radps", "not_a_push", 0.01, 100);
  cfg.slip_roll_Nm = f.num(np, "slip_roll_Nm", "not_a_push", 0, 100);
  cfg.slip_gyro_radps = f.num(np, "slip_gyro_radps", "not_a_push", 0, 100);
  cfg.off_centre_share = f.num(np, "off_centre_share", "not_a_push", 0.5, 1.0);

  const YAML::Node io = f.need(root, "imu_only", "");
  cfg.imu_gyro_radps = f.num(io, "gyro_radps", "imu_only", 0, 100);
  cfg.imu_accel_mps2 = f.num(io, "accel_mps2", "imu_only", 0, 1000);
  cfg.imu_samples = f.integer(io, "samples", "imu_only", 1, 1000, 3);

  const YAML::Node cl = f.need(root, "classifier", "");
  const std::string kind = f.str(cl, "kind", "classifier");
  if (kind == "rules") {
    cfg.classifier = ClassifierKind::kRules;
  } else if (kind == "lda") {
    cfg.classifier = ClassifierKind::kLda;
  } else if (kind == "logistic") {
    cfg.classifier = ClassifierKind::kLogistic;
  } else {
    throw ConfigError(path, "classifier.kind",
                      "must be 'rules', 'lda' or 'logistic', got '" + kind + "'");
  }
  const bool trained_kind = cfg.classifier != ClassifierKind::kRules;
  if (cl["training"]) {
    const YAML::Node t = cl["training"];
    TrainingParams& tp = cfg.training;
    const std::string w = "classifier.training";
    tp.lda_shrinkage = f.opt(t, "lda_shrinkage", w, 0, 1, tp.lda_shrinkage);
    tp.logistic_l2 = f.opt(t, "logistic_l2", w, 0, 100, tp.logistic_l2);
    tp.logistic_iterations =
        f.integer(t, "logistic_iterations", w, 1, 1000000, tp.logistic_iterations);
    tp.logistic_step = f.opt(t, "logistic_step", w, 1e-6, 10, tp.logistic_step);
  }
  if (cl["rules"]) {
    const YAML::Node r = cl["rules"];
    RuleParams& p = cfg.rules;
    const std::string w = "classifier.rules";
    p.coronal_ratio = f.opt(r, "coronal_ratio", w, 0, kBig, p.coronal_ratio);
    p.one_leg_ratio = f.opt(r, "one_leg_ratio", w, 1, kBig, p.one_leg_ratio);
    p.thigh_hip_ratio = f.opt(r, "thigh_hip_ratio", w, 0, kBig, p.thigh_hip_ratio);
    p.pelvis_hip_ratio = f.opt(r, "pelvis_hip_ratio", w, 0, kBig, p.pelvis_hip_ratio);
    p.side_ratio = f.opt(r, "side_ratio", w, 1, kBig, p.side_ratio);
    p.yaw_side_ratio = f.opt(r, "yaw_side_ratio", w, 0, kBig, p.yaw_side_ratio);
    p.knee_roll_ratio = f.opt(r, "knee_roll_ratio", w, 0, kBig, p.knee_roll_ratio);
  }
  if (cl["trained_file"]) {
    cfg.trained_file = (dir / f.str(cl, "trained_file", "classifier")).lexically_normal().string();
    if (fs::exists(cfg.trained_file)) {
      cfg.trained = load_trained_params(cfg.trained_file);
      if (!require_trained && trained_kind && cfg.trained.method != kind)
        cfg.trained = TrainedParams{};  // retraining by another method: start from nothing
      if (require_trained && trained_kind && cfg.trained.method != kind)
        throw ConfigError(path, "classifier.kind",
                          "'" + kind + "' but " + cfg.trained_file + " was trained as '" +
                              cfg.trained.method + "' (retrain: poise-campaign --train)");
      if (cfg.trained.onset_Nm > 0) {
        cfg.onset_Nm = cfg.trained.onset_Nm;
        cfg.end_Nm = std::min(cfg.end_Nm, 0.5 * cfg.onset_Nm);
      }
      if (cfg.trained.imu_gyro_radps > 0) cfg.imu_gyro_radps = cfg.trained.imu_gyro_radps;
      if (cfg.trained.imu_accel_mps2 > 0) cfg.imu_accel_mps2 = cfg.trained.imu_accel_mps2;
    } else if (trained_kind && require_trained) {
      throw ConfigError(path, "classifier.trained_file",
                        "'" + cfg.trained_file + "' not found (train it: poise-campaign --train)");
    }
  } else if (trained_kind) {
    throw ConfigError(path, "classifier.trained_file", "missing (needed for kind: " + kind + ")");
  }
  return cfg;
}

TrainedParams load_trained_params(const std::string& path) {
  const Fields f(path);
  const YAML::Node root = load_file(path);
  TrainedParams p;
  p.n_features = f.integer(root, "n_features", "", 1, 1000, 0);
  if (root["method"]) {
    p.method = f.str(root, "method", "");
    if (p.method != "lda" && p.method != "logistic")
      throw ConfigError(path, "method", "must be 'lda' or 'logistic', got '" + p.method + "'");
  }
  auto vec = [&](const YAML::Node& n, const std::string& field, std::size_t size) {
    if (!n.IsSequence() || n.size() != size)
      throw ConfigError(path, field, "must be a list of " + std::to_string(size) + " numbers");
    std::vector<double> v(size);
    for (std::size_t i = 0; i < size; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        throw ConfigError(path, field + "[" + std::to_string(i) + "]", "not a number");
      }
      if (!std::isfinite(v[i]))
        throw ConfigError(path, field + "[" + std::to_string(i) + "]", "not finite");
    }
    return v;
  };
  const auto nf = static_cast<std::size_t>(p.n_features);
  p.feature_mean = vec(f.need(root, "feature_mean", ""), "feature_mean", nf);
  p.feature_scale = vec(f.need(root, "feature_scale", ""), "feature_scale", nf);
  for (std::size_t i = 0; i < nf; ++i)
    if (p.feature_scale[i] <= 0)
      throw ConfigError(path, "feature_scale[" + std::to_string(i) + "]", "must be > 0");
  if (root["magnitude"]) {
    const YAML::Node m = root["magnitude"];
    if (!m.IsSequence() || m.size() != 10)
      throw ConfigError(path, "magnitude", "must list 10 regions");
    for (std::size_t r = 0; r < 10; ++r) {
      const std::vector<double> row =
          vec(m[r], "magnitude[" + std::to_string(r) + "]", kMagnitudeInputs);
      for (std::size_t k = 0; k < kMagnitudeInputs; ++k) p.magnitude[r][k] = row[k];
    }
  }
  if (root["tuned"]) {
    const YAML::Node t = root["tuned"];
    p.onset_Nm = f.opt(t, "onset_Nm", "tuned", 0, 100, 0);
    p.imu_gyro_radps = f.opt(t, "imu_gyro_radps", "tuned", 0, 100, 0);
    p.imu_accel_mps2 = f.opt(t, "imu_accel_mps2", "tuned", 0, 1000, 0);
  }
  const YAML::Node cls = f.need(root, "classes", "");
  if (!cls.IsSequence() || cls.size() < 2)
    throw ConfigError(path, "classes", "must list at least 2 classes");
  for (std::size_t k = 0; k < cls.size(); ++k) {
    const std::string where = "classes[" + std::to_string(k) + "]";
    p.classes.push_back(f.integer(cls[k], "region", where, 1, 10, 0));
    p.w.push_back(vec(f.need(cls[k], "w", where), where + ".w", nf));
    p.b.push_back(f.num(cls[k], "b", where, -kBig, kBig));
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
  e << YAML::Key << "magnitude" << YAML::Value << YAML::BeginSeq;
  for (const auto& row : p.magnitude)
    e << YAML::Flow << std::vector<double>(row.begin(), row.end());
  e << YAML::EndSeq;
  e << YAML::Key << "tuned" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "onset_Nm" << YAML::Value << p.onset_Nm;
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
