#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <stdlib.h>

#include "estimators/push/estimator_config.hpp"
#include "rt/config_error.hpp"

namespace poise::est {
namespace {

const std::string kYaml =
    std::string(POISE_SOURCE_DIR) + "/config/estimators/tigerbot_estimator.yaml";

// The shipped config's folder: its relative paths (robot:, trained_file:) resolve from here.
const std::string kYamlDir = std::string(POISE_SOURCE_DIR) + "/config/estimators/";

// A folder of this process's own under the system's temp dir, for the variants below; removed
// with everything in it when the tests end.
struct VariantDir {
  std::filesystem::path path;
  VariantDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "poise_est_config_XXXXXX");
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~VariantDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
const std::filesystem::path& variant_dir() {
  static const VariantDir dir;
  return dir.path;
}

// A copy of the shipped config with one line replaced, in a temp folder; the paths it names
// relative to its own folder are made absolute so they still resolve to the shipped files.
std::string variant(const std::string& from, const std::string& to, const std::string& from2 = "",
                    const std::string& to2 = "") {
  std::ifstream in(kYaml);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = std::regex_replace(ss.str(), std::regex(from), to);
  if (!from2.empty()) text = std::regex_replace(text, std::regex(from2), to2);
  text = std::regex_replace(text, std::regex("robot: \\.\\./"), "robot: " + kYamlDir + "../");
  text = std::regex_replace(text, std::regex("trained_file: tigerbot_trained\\.yaml"),
                            "trained_file: " + kYamlDir + "tigerbot_trained.yaml");
  const std::string path =
      (variant_dir() / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                        ".yaml"))
          .string();
  std::ofstream(path) << text;
  return path;
}

void expect_config_error(const std::string& path, const std::string& field) {
  try {
    load_estimator_config(path);
    ADD_FAILURE() << "no ConfigError for " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(EstimatorConfig, loads_the_shipped_tigerbot_config_with_the_robot_channel_map) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  EXPECT_EQ(cfg.current.n_channels, 11);
  EXPECT_EQ(cfg.channel_short[0], "LAL");
  EXPECT_EQ(cfg.channel_short[10], "WY");
  EXPECT_EQ(cfg.waist_channel, 10);
  EXPECT_EQ(cfg.leg_channel[1][model::kKnee], 7);  // RK
  EXPECT_EQ(cfg.leg_channel[0][model::kAnklePitch], 0);  // LAL
  EXPECT_EQ(cfg.leg_channel[0][model::kHipYaw], -1);     // not sensed
  EXPECT_DOUBLE_EQ(cfg.current.cal[3].shunt_ohm, 0.08);
  EXPECT_DOUBLE_EQ(cfg.current.cal[3].filter_tau_s, 0.047);
  // Knees are not in the sagittal sum.
  EXPECT_EQ(cfg.sagittal_mask & (1u << 2), 0u);
  EXPECT_NE(cfg.sagittal_mask & (1u << 0), 0u);
}

TEST(EstimatorConfig, per_channel_calibration_overrides_the_robot_nominal) {
  const std::string p = variant("calibration: \\[\\]",
                                "calibration: [{channel: 4, shunt_ohm: 0.1, offset_counts: 2}]");
  const EstimatorConfig cfg = load_estimator_config(p);
  std::filesystem::remove(p);
  EXPECT_DOUBLE_EQ(cfg.current.cal[4].shunt_ohm, 0.1);
  EXPECT_DOUBLE_EQ(cfg.current.cal[4].offset_counts, 2.0);
  EXPECT_DOUBLE_EQ(cfg.current.cal[5].shunt_ohm, 0.08);
}

// A board other than the robot YAML's (current.board): every channel, before per-channel
// calibration; e.g. an oversampling board whose frames carry 14-bit sums and a fast RC.
TEST(EstimatorConfig, a_board_block_overrides_every_channel_then_calibration_one) {
  const std::string p = variant("calibration: \\[\\]",
                                "board: {adc_bits: 14, filter_tau_s: 0.001, offset_counts: -7.5}\n"
                                "  calibration: [{channel: 4, filter_tau_s: 0.002}]",
                                "undo_filter_lag: true", "undo_filter_lag: false");
  const EstimatorConfig cfg = load_estimator_config(p);
  std::filesystem::remove(p);
  EXPECT_EQ(cfg.current.cal[0].adc_bits, 14);
  EXPECT_EQ(cfg.current.cal[0].max_counts(), 16383);
  EXPECT_DOUBLE_EQ(cfg.current.cal[10].offset_counts, -7.5);
  EXPECT_DOUBLE_EQ(cfg.current.cal[3].filter_tau_s, 0.001);
  EXPECT_DOUBLE_EQ(cfg.current.cal[4].filter_tau_s, 0.002);
  EXPECT_DOUBLE_EQ(cfg.current.cal[4].shunt_ohm, 0.08);
  expect_config_error(variant("calibration: \\[\\]", "board: {adc_bit: 14}"), "current.board");
}

TEST(EstimatorConfig, loads_the_fast_board_config_with_its_chain_and_ramp_window) {
  const EstimatorConfig cfg = load_estimator_config(
      std::string(POISE_SOURCE_DIR) + "/config/estimators/tigerbot_fastboard_estimator.yaml");
  for (int c = 0; c < cfg.current.n_channels; ++c) {
    EXPECT_EQ(cfg.current.cal[c].adc_bits, 14);
    EXPECT_DOUBLE_EQ(cfg.current.cal[c].filter_tau_s, 0.001);
    EXPECT_DOUBLE_EQ(cfg.current.cal[c].offset_counts, -7.5);
  }
  EXPECT_EQ(cfg.current.cal[0].max_counts() - cfg.current.saturation_margin_counts, 16 * 1023);
  EXPECT_EQ(cfg.onset_detector, OnsetDetector::kRampFit);
  EXPECT_EQ(cfg.ramp_window_samples, 3);
  EXPECT_FALSE(cfg.current.undo_filter_lag);
}

TEST(EstimatorConfig, names_file_and_field_of_a_bad_value) {
  expect_config_error(variant("lag_smoothing_s: 0.008", "lag_smoothing_s: -1"),
                      "current.lag_smoothing_s");
  expect_config_error(variant("onset_samples: 1", "onset_samples: 2.5"), "detector.onset_samples");
  expect_config_error(variant("kind: ramp_fit", "kind: wavelet"), "detector.kind");
  expect_config_error(variant("reference_samples: 20", "reference_samples: 125"),
                      "detector.ramp.reference_samples");
  expect_config_error(variant("kind: logistic ", "kind: forest "), "classifier.kind");
  expect_config_error(variant("sagittal: \\[LAL", "sagittal: [XYZ"), "planes.sagittal[0]");
  expect_config_error(variant("medium_max_Nm: 5.5", "medium_max_Nm: 1.0"),
                      "magnitude.medium_max_Nm");
  expect_config_error(
      variant("kind: ramp_fit", "kind: lead_lag", "  end_Nm: 0.06", "  end_Nm: 0.5"),
      "detector.end_Nm");
  expect_config_error(variant("calibration: \\[\\]", "calibration: [{channel: 30}]"),
                      "current.calibration[0].channel");
}

// The trained file's onset directions: read into the loop's fixed array; a weight vector that is
// not unit length is refused, naming the entry.
TEST(EstimatorConfig, reads_the_trained_onset_directions_and_refuses_one_not_of_unit_length) {
  TrainedParams p = load_estimator_config(kYaml).trained;
  OnsetDirection d;
  d.region = 1;
  d.w[3] = d.w[8] = M_SQRT1_2;
  d.onset_Nm = 0.02;
  p.onset_directions = {d};
  const std::string trained = (variant_dir() / "directions_trained.yaml").string();
  save_trained_params(trained, p, "one direction");
  const std::string yaml =
      variant("trained_file: tigerbot_trained\\.yaml", "trained_file: " + trained);
  const EstimatorConfig cfg = load_estimator_config(yaml);
  ASSERT_EQ(cfg.n_onset_directions, 1);
  EXPECT_NEAR(cfg.onset_direction[0].w[8], M_SQRT1_2, 1e-9);
  EXPECT_DOUBLE_EQ(cfg.onset_direction[0].onset_Nm, 0.02);
  p.onset_directions[0].w[3] = 1.0;
  save_trained_params(trained, p, "not unit");
  try {
    load_estimator_config(yaml);
    ADD_FAILURE() << "no ConfigError for a direction that is not unit length";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), trained);
    EXPECT_EQ(e.field(), "onset_directions[0].w");
  }
  std::filesystem::remove(yaml);
  std::filesystem::remove(trained);
}

TEST(EstimatorConfig, reads_the_baseline_relearning_and_names_a_bad_value) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  EXPECT_TRUE(cfg.relearn.enabled);
  EXPECT_DOUBLE_EQ(cfg.relearn.after_move_rad, 0.1);
  EXPECT_DOUBLE_EQ(cfg.relearn.max_shift_Nm, 0.5);
  expect_config_error(variant("still_s: 0.3 ", "still_s: -1 "), "baseline.relearn.still_s");
  expect_config_error(variant("at_pose_rad: 0.02 ", "at_pose_rad: 0.2 "),
                      "baseline.relearn.at_pose_rad");
  expect_config_error(variant("max_shift_Nm: 0.5 ", "max_shift_Nm: lots "),
                      "baseline.relearn.max_shift_Nm");
  expect_config_error(variant("steady_Nm: 0.02 ", "steady_Nm: 0.02\n    steady_s: 1 "),
                      "baseline.relearn");
}

TEST(EstimatorConfig, refuses_a_lag_smoothing_longer_than_the_filter) {
  expect_config_error(variant("lag_smoothing_s: 0.008", "lag_smoothing_s: 0.2"),
                      "current.lag_smoothing_s");
}

TEST(EstimatorConfig, missing_file_is_a_config_error) {
  EXPECT_THROW(load_estimator_config("/nonexistent/x.yaml"), ConfigError);
}

TEST(EstimatorConfig, a_trained_kind_without_its_trained_file_is_a_config_error) {
  expect_config_error(variant("kind: logistic", "kind: lda", "trained_file: tigerbot_trained.yaml",
                              "trained_file: nope.yaml"),
                      "classifier.trained_file");
  expect_config_error(variant("trained_file: tigerbot_trained.yaml", "trained_file: nope.yaml"),
                      "classifier.trained_file");
}

TEST(EstimatorConfig, a_trained_file_of_another_method_is_a_config_error_unless_retraining) {
  const std::string p = variant("kind: logistic", "kind: lda");
  try {
    load_estimator_config(p);
    ADD_FAILURE() << "no ConfigError for the method";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.field().find("classifier.kind"), std::string::npos) << e.what();
  }
  // poise-campaign --train: the other method's file is ignored, not an error.
  const EstimatorConfig cfg = load_estimator_config(p, /*require_trained=*/false);
  EXPECT_EQ(cfg.classifier, ClassifierKind::kLda);
  EXPECT_EQ(cfg.trained.n_features, 0);
  std::filesystem::remove(p);
}

// A trained file written for another feature layout: refused, naming its n_features, except
// when retraining, which keeps its tuned thresholds and drops its weights.
TEST(EstimatorConfig, a_trained_file_of_another_feature_count_is_a_config_error_unless_retraining) {
  const EstimatorConfig shipped = load_estimator_config(kYaml);
  TrainedParams old = shipped.trained;
  old.n_features -= 48;  // the layout before each segment was also read over its own load
  old.feature_mean.resize(static_cast<std::size_t>(old.n_features));
  old.feature_scale.resize(static_cast<std::size_t>(old.n_features));
  for (std::vector<double>& w : old.w) w.resize(static_cast<std::size_t>(old.n_features));
  const std::string trained = (variant_dir() / "older_layout_trained.yaml").string();
  save_trained_params(trained, old, "an older feature layout");
  const std::string p = variant("trained_file: tigerbot_trained\\.yaml", "trained_file: " + trained);
  try {
    load_estimator_config(p);
    ADD_FAILURE() << "no ConfigError for the feature count";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), trained);
    EXPECT_EQ(e.field(), "n_features");
    EXPECT_NE(std::string(e.what()).find(std::to_string(shipped.trained.n_features)),
              std::string::npos)
        << e.what();
  }
  const EstimatorConfig retrain = load_estimator_config(p, /*require_trained=*/false);
  EXPECT_EQ(retrain.trained.n_features, 0);
  EXPECT_TRUE(retrain.trained.classes.empty());
  EXPECT_DOUBLE_EQ(retrain.onset_Nm, shipped.onset_Nm);
  std::filesystem::remove(p);
  std::filesystem::remove(trained);
}

TEST(EstimatorConfig, loads_the_training_settings) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  EXPECT_EQ(cfg.classifier, ClassifierKind::kLogistic);
  EXPECT_EQ(cfg.trained.method, "logistic");
  EXPECT_DOUBLE_EQ(cfg.training.logistic_l2, 0.001);
  EXPECT_EQ(cfg.training.logistic_iterations, 3000);
  expect_config_error(variant("logistic_step: 0.5", "logistic_step: -1"),
                      "classifier.training.logistic_step");
}

}  // namespace
}  // namespace poise::est
