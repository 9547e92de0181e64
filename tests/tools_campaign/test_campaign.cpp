#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "drivers/sim/sim_config.hpp"
#include "estimators/model/robot_model.hpp"
#include "rt/config_error.hpp"
#include "tools/campaign/campaign_report.hpp"
#include "tools/campaign/campaign_runner.hpp"
#include "tools/campaign/controllers.hpp"
#include "tools/campaign/recording_training.hpp"
#include "tools/campaign/impulse_sweep.hpp"
#include "tools/campaign/trial.hpp"
#include "tools/campaign/trial_wire.hpp"
#include "tools/campaign/training.hpp"

namespace poise::campaign {
namespace {

const std::string kSrc = POISE_SOURCE_DIR;
const std::string kCampaignYaml = kSrc + "/config/estimators/tigerbot_campaign.yaml";

TrialContext context() {
  const char* argv[] = {"poise-campaign", "--config", kCampaignYaml.c_str(), "--json", "/dev/null"};
  TrialContext ctx;
  ctx.campaign = load_campaign_config(5, const_cast<char**>(argv));
  ctx.sim = sim::load_sim_config(ctx.campaign.sim_yaml);
  ctx.est = est::load_estimator_config(ctx.campaign.estimator_yaml);
  ctx.model =
      std::make_shared<const model::RobotModel>(model::load_robot_model(ctx.est.robot_yaml));
  return ctx;
}

TEST(Campaign, a_soft_chest_push_on_the_sim_is_detected_classified_and_its_direction_known) {
  const TrialContext ctx = context();
  TrialSpec s;
  s.seed = 424242;
  s.region = 1;
  s.magnitude_class = 1;
  s.magnitude_Nm = 1.5;
  s.from_deg = 0;
  s.duration_s = 0.1;
  s.t_push_s = 1.0;
  s.length_s = 2.0;
  s.record = true;
  const TrialResult r = run_trial(ctx, s);
  ASSERT_FALSE(r.sim_fault) << r.fault_where;
  // The recorded step trace, standing before the push: the soles 0.1 m apart on either side of
  // the ground frame's origin, both on the floor, the centre of mass and its capture point over
  // the soles (a still robot: the two agree).
  ASSERT_FALSE(r.series.empty());
  const SeriesPoint& p0 = r.series.front();
  ASSERT_LT(p0.t_s, s.t_push_s);
  EXPECT_EQ(p0.feet_on, 3u);
  EXPECT_NEAR(p0.foot_y[0], 0.05, 0.01);
  EXPECT_NEAR(p0.foot_y[1], -0.05, 0.01);
  EXPECT_NEAR(p0.foot_z[0], 0.0, 0.005);
  EXPECT_LT(std::abs(p0.com_x), 0.05);
  EXPECT_NEAR(p0.true_cp_x, p0.com_x, 0.005);
  EXPECT_NEAR(r.true_Nm, 1.5, 1e-6);
  ASSERT_TRUE(r.current.detected);
  EXPECT_EQ(r.current.false_alarms, 0);
  EXPECT_LT(r.current.latency_ms, 100.0);
  EXPECT_TRUE(r.imu.detected);
  EXPECT_TRUE(r.classified);
  EXPECT_EQ(r.current.sagittal_dir, -1);  // pushed from the front: falls backwards
  EXPECT_FALSE(r.fallen);
  EXPECT_GT(r.est_Nm, 0.0);
}

// "poise@imu": the same controller on the same push, driven by the IMU-only estimate. Both
// counter the chest push; on the thesis board the IMU's estimate starts the pose earlier (its
// detection leads the currents' behind the 47 ms filter), so the two runs differ, and the IMU
// estimate's torque and class are recorded.
TEST(Campaign, poise_on_the_imu_estimate_counters_the_same_push_earlier_on_the_thesis_board) {
  const TrialContext ctx = context();
  TrialSpec s;
  s.seed = 7;
  s.region = 1;
  s.magnitude_class = 2;
  s.magnitude_Nm = 4.0;
  s.from_deg = 0;
  s.duration_s = 0.1;
  s.t_push_s = 1.5;
  s.length_s = 3.0;
  s.controller = "poise";
  const TrialResult cur = run_trial(ctx, s);
  s.controller = "poise@imu";
  const TrialResult imu = run_trial(ctx, s);
  for (const TrialResult* r : {&cur, &imu}) {
    ASSERT_FALSE(r->sim_fault) << r->fault_where;
    EXPECT_FALSE(r->fallen) << r->spec.controller;
    EXPECT_GE(r->counter_ms, 0.0) << r->spec.controller;
    EXPECT_TRUE(r->imu.detected);
    EXPECT_GT(r->imu_est_Nm, 0.0);
    EXPECT_EQ(r->fall_ms, -1.0);
  }
  EXPECT_LT(imu.counter_ms, cur.counter_ms);
  EXPECT_THROW(parse_controller_entry("poise@currents"), ConfigError);
  EXPECT_EQ(parse_controller_entry("poise@imu").controller, "poise");
  EXPECT_TRUE(parse_controller_entry("poise@imu").imu_estimate);
  EXPECT_FALSE(parse_controller_entry("hold").imu_estimate);
}

TEST(Campaign, a_trial_result_crosses_between_ranks_unchanged) {
  // What run_trials sends between MPI ranks: every field, bit for bit (a recorded series, the
  // features, a NaN included), so N ranks give the results of one process.
  const TrialContext ctx = context();
  TrialSpec s;
  s.index = 3;
  s.seed = 99;
  s.region = 9;
  s.magnitude_class = 2;
  s.magnitude_Nm = 4.0;
  s.from_deg = 90;
  s.t_push_s = 0.8;
  s.length_s = 1.6;
  s.record = true;
  TrialResult r = run_trial(ctx, s);
  ASSERT_TRUE(r.classified);
  ASSERT_FALSE(r.series.empty());
  ASSERT_FALSE(r.features.empty());
  r.quiet_peak_imu = std::numeric_limits<double>::quiet_NaN();
  auto back = decode_results(encode_results({{7, r}}));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].first, 7u);
  EXPECT_TRUE(std::isnan(back[0].second.quiet_peak_imu));
  r.quiet_peak_imu = back[0].second.quiet_peak_imu = 0;  // NaN != NaN
  EXPECT_TRUE(back[0].second == r);
}

TEST(Campaign, the_same_seed_gives_the_same_trials_and_results) {
  const TrialContext ctx = context();
  CampaignConfig c = ctx.campaign;
  c.trials = 2;
  c.quiet_trials = 0;
  c.regions = {5, 9};
  c.classes = {1};
  const auto a = make_trial_specs(c);
  const auto b = make_trial_specs(c);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].region, 9);
  EXPECT_EQ(a[0].magnitude_Nm, b[0].magnitude_Nm);
  const auto ra = run_trials(ctx, a, 2, false);
  const auto rb = run_trials(ctx, a, 1, false);
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].current.latency_ms, rb[i].current.latency_ms);
    EXPECT_EQ(ra[i].est_Nm, rb[i].est_Nm);
    EXPECT_EQ(ra[i].rule_region, rb[i].rule_region);
  }
  const nlohmann::json s = summarize(c, ra);
  EXPECT_EQ(s["hold"]["pushed_trials"].get<int>(), 2);
  EXPECT_TRUE(s["hold"]["region"]["rules"]["rows"].contains("R9"));
}

TEST(Campaign, latency_is_reported_as_the_ratio_of_the_p50s_and_push_by_push) {
  // Three pushes both detectors found: current 10, 20, 30 ms against the IMU's 10, 10, 40 ms.
  // The ratio of the p50s is 20 / 10 = 2; push by push the ratios are 1, 2, 0.75, median 1.
  const TrialContext ctx = context();
  CampaignConfig c = ctx.campaign;
  std::vector<TrialResult> rs(3);
  const double cur[3] = {10, 20, 30}, imu[3] = {10, 10, 40};
  for (int k = 0; k < 3; ++k) {
    TrialResult& r = rs[static_cast<std::size_t>(k)];
    r.spec.index = k;
    r.spec.controller = "hold";
    r.spec.region = 1;
    r.spec.magnitude_class = 1;
    r.current.detected = r.imu.detected = true;
    r.current.latency_ms = cur[k];
    r.imu.latency_ms = imu[k];
  }
  const nlohmann::json s = summarize(c, rs);
  EXPECT_DOUBLE_EQ(s["hold"]["detection"]["ratio_p50"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s["hold"]["detection"]["paired_ratio_p50"].get<double>(), 1.0);
}

TEST(Campaign, push_points_are_drawn_within_each_regions_area_or_fixed_on_request) {
  const TrialContext ctx = context();
  CampaignConfig c = ctx.campaign;
  c.trials = 200;
  c.quiet_trials = 0;
  const auto specs = make_trial_specs(c);
  std::array<std::array<double, 3>, 10> lo{}, hi{};
  for (const TrialSpec& s : specs)
    for (std::size_t ax = 0; ax < 3; ++ax) {
      const auto& area = c.area_m[static_cast<std::size_t>(s.region - 1)][ax];
      EXPECT_GE(s.offset_m[ax], area[0]);
      EXPECT_LE(s.offset_m[ax], area[1]);
      lo[static_cast<std::size_t>(s.region - 1)][ax] =
          std::min(lo[static_cast<std::size_t>(s.region - 1)][ax], s.offset_m[ax]);
      hi[static_cast<std::size_t>(s.region - 1)][ax] =
          std::max(hi[static_cast<std::size_t>(s.region - 1)][ax], s.offset_m[ax]);
    }
  // The shipped areas: the chest spans 6 cm across, and 20 draws use most of it.
  EXPECT_DOUBLE_EQ(c.area_m[0][1][1] - c.area_m[0][1][0], 0.06);
  EXPECT_GT(hi[0][1] - lo[0][1], 0.04);
  EXPECT_GT(hi[8][0] - lo[8][0], 0.03);  // R9 varies fore-aft
  // Seeded: the same config gives the same points; --fixed-points puts every push at the sim's
  // point and leaves the other draws as they were.
  EXPECT_EQ(make_trial_specs(c)[7].offset_m, specs[7].offset_m);
  c.fixed_points = true;
  const auto fixed = make_trial_specs(c);
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    EXPECT_EQ(fixed[i].offset_m, (std::array<double, 3>{0, 0, 0}));
    EXPECT_EQ(fixed[i].magnitude_Nm, specs[i].magnitude_Nm);
  }
}

int run_cli(const std::string& args) {
  const std::string cmd = std::string(POISE_CAMPAIGN_BIN) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(CampaignCli, bad_input_exits_2) {
  EXPECT_EQ(run_cli("--config " + kCampaignYaml + " --json /dev/null --regions R11"), 2);
  EXPECT_EQ(run_cli("--config " + kCampaignYaml + " --json /dev/null --magnitudes huge"), 2);
  EXPECT_EQ(run_cli("--config " + kCampaignYaml + " --json /dev/null --controllers nope"), 2);
  EXPECT_EQ(run_cli("--config /nonexistent.yaml --json /dev/null"), 2);
  EXPECT_EQ(run_cli("--config " + kCampaignYaml + " --json /dev/null --trained /nonexistent.yaml"),
            2);
  EXPECT_EQ(run_cli("--config " + kCampaignYaml + " --json /dev/null --settle-s -1"), 2);
  EXPECT_EQ(run_cli("--config " + kCampaignYaml +
                    " --json /dev/null --controllers hold --magnitude-controllers poise"),
            2);
  EXPECT_EQ(run_cli("--config " + kCampaignYaml), 2);  // nothing to write
  EXPECT_EQ(run_cli("--config " + kCampaignYaml + " --step-figure /tmp --step-push R9:front:5"), 2);
  EXPECT_EQ(run_cli("--config " + kCampaignYaml + " --step-figure /tmp --step-push R1:front"), 2);
  EXPECT_EQ(run_cli("--help"), 0);
}

TEST(CampaignCli, a_small_campaign_writes_rows_summary_and_plots) {
  const std::string dir = testing::TempDir() + "/campaign_test_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  ASSERT_EQ(run_cli("--config " + kCampaignYaml + " --json " + dir + "/out.json --trials 2 " +
                    "--quiet-trials 0 --regions R4,R10 --magnitudes soft --plots " + dir +
                    " --no-progress --seed 3"),
            0);
  std::ifstream in(dir + "/out.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["trials"].size(), 2u);
  EXPECT_TRUE(j["summary"]["hold"].contains("detection"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/R4.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/R10.svg"));
  std::filesystem::remove_all(dir);
}

// --train pools every listed controller's trials (the classifier trained across controllers);
// --series keeps every trial's time series, with the sim's true supply currents.
TEST(CampaignCli, train_pools_every_listed_controller_and_series_keeps_every_trial) {
  const std::string dir = testing::TempDir() + "/campaign_train_test_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  ASSERT_EQ(run_cli("--config " + kCampaignYaml + " --json " + dir + "/out.json --trials 2 " +
                    "--quiet-trials 0 --regions R1,R5 --magnitudes soft --controllers hold,poise " +
                    "--train " + dir + "/trained.yaml --series --no-progress --seed 4"),
            0);
  std::ifstream in(dir + "/out.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["trials"].size(), 4u);
  EXPECT_EQ(j["training"]["samples"].get<int>(), 4);
  for (const nlohmann::json& t : j["trials"]) {
    ASSERT_TRUE(t.contains("series"));
    EXPECT_EQ(t["series"]["supply_counts"].size(), t["series"]["t_s"].size());
    EXPECT_EQ(t["series"]["supply_counts"][0].size(), 11u);
  }
  std::ifstream tf(dir + "/trained.yaml");
  std::string first_line;
  std::getline(tf, first_line);
  EXPECT_NE(first_line.find("--controllers hold,poise"), std::string::npos) << first_line;
  std::filesystem::remove_all(dir);
}

// The magnitude regression: per region, pooled over the listed controllers and, when the trials
// hold more than one controller, one per controller from its own trials; an input constant over
// a region's trials (the commanded motion under hold) gets coefficient 0.
TEST(Training, fits_a_magnitude_regression_per_controller_and_a_pooled_one) {
  est::EstimatorConfig cfg = est::load_estimator_config(context().campaign.estimator_yaml);
  cfg.training.logistic_iterations = 50;
  cfg.training.magnitude_ridge = 0.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.5, 1.5);
  constexpr std::size_t kCmd = 3 + est::kFeatureSegments;  // the commanded motion's input
  // The true torque: 2·u0 + 1 under hold, 1·u0 + 3·u_cmd under poise (whose command moves).
  auto trials = [&](const std::string& controller, int n) {
    std::vector<TrialResult> out;
    for (int i = 0; i < n; ++i) {
      TrialResult r;
      r.spec.controller = controller;
      r.spec.region = 1 + i % 2;
      r.spec.from_deg = 0;
      r.classified = true;
      r.features.assign(72, 0.0);
      for (double& f : r.features) f = u01(rng);
      for (std::size_t k = 0; k + 1 < est::kMagnitudeInputs; ++k) r.magnitude_inputs[k] = u01(rng);
      r.magnitude_inputs[est::kMagnitudeInputs - 1] = 1.0;
      if (controller == "hold") r.magnitude_inputs[kCmd] = 0.0;
      const auto& m = r.magnitude_inputs;
      r.true_Nm = controller == "hold" ? 2.0 * m[0] + 1.0 : m[0] + 3.0 * m[kCmd];
      out.push_back(r);
    }
    return out;
  };
  std::vector<TrialResult> all = trials("hold", 80);
  for (const TrialResult& r : trials("poise", 80)) all.push_back(r);
  const TrainingReport rep = train_from_trials(cfg, all, 5.0, kThresholdMargin, {"hold"});
  ASSERT_EQ(rep.params.magnitude_by_controller.size(), 2u);
  for (std::size_t region = 0; region < 2; ++region) {
    const auto& hold = rep.params.magnitude_for("hold")[region];
    const auto& poise = rep.params.magnitude_for("poise")[region];
    EXPECT_NEAR(hold[0], 2.0, 1e-6);
    EXPECT_NEAR(hold[est::kMagnitudeInputs - 1], 1.0, 1e-6);
    EXPECT_EQ(hold[kCmd], 0.0);  // constant over hold's trials
    EXPECT_NEAR(poise[0], 1.0, 1e-6);
    EXPECT_NEAR(poise[kCmd], 3.0, 1e-6);
    EXPECT_NEAR(poise[est::kMagnitudeInputs - 1], 0.0, 1e-6);
    // The pooled rows: hold's alone (--magnitude-controllers hold), for any other controller.
    EXPECT_NEAR(rep.params.magnitude_for("thesis")[region][0], 2.0, 1e-6);
  }
  // A ridge shrinks the standardised coefficients towards zero.
  cfg.training.magnitude_ridge = 10.0;
  const TrainingReport ridged = train_from_trials(cfg, all, 5.0, kThresholdMargin, {"hold"});
  const double shrunk = ridged.params.magnitude_for("poise")[0][kCmd];
  EXPECT_GT(shrunk, 0.5);
  EXPECT_LT(shrunk, 3.0 - 1e-3);
  // One controller in the trials: its regression is the pooled one, no own rows.
  const TrainingReport one = train_from_trials(cfg, trials("hold", 80), 5.0, kThresholdMargin);
  EXPECT_TRUE(one.params.magnitude_by_controller.empty());
}

// The ramp fit's onset directions: learned from a file that has none, per region the principal
// direction of its pushes' onset changes (sign-free: pushes from either side share it); kept
// from one that has them, with the margin over each one's quiet peak.
TEST(Training, learns_each_regions_onset_direction_then_its_threshold) {
  est::EstimatorConfig cfg = est::load_estimator_config(context().campaign.estimator_yaml);
  cfg.training.logistic_iterations = 20;
  cfg.trained.onset_directions.clear();
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  // Region 1: both hips (channels 3, 8) together, from the front or behind; region 9: the knees
  // (2, 7) against each other.
  std::vector<TrialResult> all;
  for (int i = 0; i < 40; ++i) {
    TrialResult r;
    r.spec.controller = "hold";
    r.spec.region = i % 2 == 0 ? 1 : 9;
    r.classified = true;
    r.features.assign(static_cast<std::size_t>(est::PushFeatures::size(11)), 0.5);
    r.features[0] = r.spec.region;
    r.onset_change.assign(11, 0.0);
    const double side = i % 4 < 2 ? 1.0 : -1.0;
    for (double& v : r.onset_change) v = noise(rng);
    if (r.spec.region == 1) r.onset_change[3] += side, r.onset_change[8] += side;
    else r.onset_change[2] += side, r.onset_change[7] -= side;
    all.push_back(r);
  }
  const TrainingReport rep = train_from_trials(cfg, all, 5.0, kThresholdMargin);
  ASSERT_EQ(rep.params.onset_directions.size(), 2u);
  const est::OnsetDirection& chest = rep.params.onset_directions[0];
  const est::OnsetDirection& side = rep.params.onset_directions[1];
  EXPECT_EQ(chest.region, 1);
  EXPECT_NEAR(chest.w[3], M_SQRT1_2, 0.03);
  EXPECT_NEAR(chest.w[8], M_SQRT1_2, 0.03);
  EXPECT_EQ(side.region, 9);
  EXPECT_NEAR(std::abs(side.w[2] - side.w[7]), 2.0 * M_SQRT1_2, 0.05);
  EXPECT_EQ(chest.onset_Nm, 0.0);  // learned, not yet tuned
  // The next pass keeps them and sets each threshold over its quiet peak.
  cfg.trained.onset_directions = rep.params.onset_directions;
  for (TrialResult& r : all) r.quiet_peak_direction_Nm = {0.01, 0.02};
  all[5].quiet_peak_direction_Nm = {0.03, 0.02};
  const TrainingReport again = train_from_trials(cfg, all, 5.0, kThresholdMargin);
  ASSERT_EQ(again.params.onset_directions.size(), 2u);
  EXPECT_EQ(again.params.onset_directions[0].w, chest.w);
  EXPECT_NEAR(again.params.onset_directions[0].onset_Nm, kThresholdMargin * 0.03, 1e-12);
  EXPECT_NEAR(again.params.onset_directions[1].onset_Nm, kThresholdMargin * 0.02, 1e-12);
}

TEST(ImpulseSweep, svgs_show_each_controllers_trials_by_outcome_and_its_survival_step) {
  const std::string dir = ::testing::TempDir() + "/sweep_svg_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  auto trial = [](double peak_Nm, bool fallen, bool returned) {
    TrialResult t;
    t.spec.magnitude_Nm = peak_Nm;
    t.fallen = fallen;
    t.returned_to_standing = returned;
    return t;
  };
  SweepCell poise_cell{"poise", 1, 0.0, "front", 6.0, 7.0, true, {}};
  poise_cell.trials = {trial(4.0, false, true), trial(6.0, false, false), trial(7.0, true, false)};
  SweepCell passive_cell{"passive", 1, 0.0, "front", 4.0, 5.0, true, {}};
  passive_cell.trials = {trial(4.0, false, true), trial(5.0, true, false)};
  SweepCell back_cell{"poise", 1, 180.0, "back", 9.0, 10.0, true, {}};
  back_cell.trials = {trial(9.0, false, true)};
  write_sweep_svgs(dir, {poise_cell, passive_cell, back_cell}, 0.1);
  std::ifstream in(dir + "/sweep_R1_front.svg");
  ASSERT_TRUE(in) << "no sweep_R1_front.svg";
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto count = [&svg](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<circle"), 5u);  // the front's five trials, the back's in its own file
  EXPECT_NE(svg.find(">poise<"), std::string::npos);
  EXPECT_NE(svg.find(">passive<"), std::string::npos);
  EXPECT_EQ(count(">back to standing<"), 2u);  // a code axis per controller's panel
  char poise_step[64];
  std::snprintf(poise_step, sizeof poise_step, "survived up to %.3f", push_impulse_Nms(6.0, 0.1));
  EXPECT_NE(svg.find(poise_step), std::string::npos) << svg;
  EXPECT_TRUE(std::filesystem::exists(dir + "/sweep_R1_back.svg"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace poise::campaign
