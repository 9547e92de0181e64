// poise-campaign: many seeded simulated pushes, the current-based estimator and the IMU-only
// detector on the same pushes, every controller on the same pushes, per-trial rows and summary
// tables (docs/estimation.md). Exit 0 ok, 1 runtime failure, 2 bad command line or config.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "drivers/sim/sim_config.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimator_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/policy_names.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/poised/pipeline_setup.hpp"
#include "rt/yaml_fields.hpp"
#include "tools/campaign/campaign_config.hpp"
#include "tools/campaign/campaign_report.hpp"
#include "tools/campaign/campaign_runner.hpp"
#include "estimators/push/imu_only_detector.hpp"
#include "tools/campaign/controllers.hpp"
#include "tools/campaign/fault_campaign.hpp"
#include "tools/campaign/impulse_sweep.hpp"
#include "tools/campaign/step_figure.hpp"
#include "tools/campaign/svg_plot.hpp"
#include "tools/campaign/training.hpp"
#include "tools/mpi/mpi_session.hpp"

namespace {


int run_faults(int argc, char** argv, const poise::MpiSession& mpi) {
  using namespace poise;
  if (mpi.size() > 1)
    throw ConfigError("command line", "--faults",
                      "the fault campaign runs in one process (its trials are not spread over MPI "
                      "ranks): run it without mpirun, with --threads");
  const CliArgs args(argc, argv,
                     {.valued = {"--faults", "--poised", "--controllers", "--seeds", "--seed",
                                 "--threads", "--json"},
                      .switches = {"--no-progress"}});
  campaign::FaultCampaignConfig fc;
  fc.poised_yaml = args.str("--poised", "config/tigerbot.yaml");
  fc.controller = args.str("--controllers", "");
  const std::string list = args.required("--faults");
  if (list == "standard") {
    fc.faults = campaign::standard_faults();
  } else {
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ';'))
      if (!item.empty()) fc.faults.push_back(item);
  }
  if (fc.faults.empty()) throw ConfigError("command line", "--faults", "no fault given");
  fc.seeds = static_cast<int>(args.integer("--seeds", 3, 1, 1000));
  fc.seed = static_cast<uint64_t>(args.integer("--seed", 1, 0, 1'000'000'000));
  fc.threads = static_cast<int>(args.integer("--threads", 0, 0, 256));
  fc.progress = !args.has("--no-progress");
  const std::string json_out = args.required("--json");
  const std::vector<campaign::FaultTrial> trials = campaign::run_fault_campaign(fc);
  const nlohmann::json summary = campaign::fault_summary(fc, trials);
  std::cout << campaign::fault_summary_text(summary);
  nlohmann::json out;
  out["config"] = {{"poised", fc.poised_yaml}, {"controller", fc.controller}, {"seeds", fc.seeds},
                   {"seed", fc.seed}, {"t_ref_s", fc.t_ref_s}, {"push", fc.push},
                   {"push_lead_s", fc.push_lead_s}, {"faults", fc.faults}};
  out["summary"] = summary;
  out["trials"] = nlohmann::json::array();
  for (const campaign::FaultTrial& t : trials) out["trials"].push_back(campaign::fault_trial_row(t));
  std::ofstream f(json_out);
  if (!f) throw ConfigError(json_out, "--json", "cannot write");
  f << out.dump(1) << "\n";
  return kExitOk;
}

int run(int argc, char** argv, const poise::MpiSession& mpi) {
  using namespace poise;
  // --faults: the fault campaign (fault_campaign.hpp), on poised's own pipeline.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--faults") return run_faults(argc, argv, mpi);
  campaign::CampaignConfig cfg = campaign::load_campaign_config(argc, argv);
  if (cfg.help) {
    std::cout << campaign::usage();
    return kExitOk;
  }
  campaign::TrialContext ctx;
  ctx.sim = sim::load_sim_config(cfg.sim_yaml);
  if (cfg.settle_s > 0) ctx.sim.settle_s = cfg.settle_s;
  ctx.est = est::load_estimator_config(cfg.estimator_yaml, cfg.train_out.empty(), cfg.trained_file);
  ctx.model =
      std::make_shared<const model::RobotModel>(model::load_robot_model(ctx.est.robot_yaml));
  // The run's robot is the estimator's (its model); the simulator and the policy must name it.
  yaml::require_same_robot(cfg.sim_yaml, "robot", ctx.sim.robot.file, cfg.estimator_yaml,
                           ctx.est.robot_yaml);
  ctx.campaign = cfg;
  ctx.mpi = &mpi;
  // Under mpirun every rank runs its share of the trials and gets every result (run_trials);
  // rank 0 alone prints, plots, trains and writes, so the files are those of one process.
  const bool root = mpi.rank() == 0;
  ctx.health_channels = health_channels(*ctx.model, ctx.est, policy::policy_joints(*ctx.model));
  for (const std::string& c : cfg.controllers) {
    campaign::make_controller(c, {ctx.est.robot_yaml, ctx.model->standing(), cfg.policy_yaml});
  }
  if (!cfg.plots_dir.empty()) std::filesystem::create_directories(cfg.plots_dir);

  if (!cfg.step_figure_dir.empty()) {
    if (!root) return kExitOk;  // one trial: rank 0 draws it, the others have nothing to share
    const campaign::TrialResult r = campaign::write_step_figure(ctx);
    // The soles 0.2 s after touchdown (the simulator's), against where they stood.
    double moved_m[2] = {0, 0};
    if (r.step_touchdown_ms >= 0 && !r.series.empty()) {
      const double t = r.spec.t_push_s + 1e-3 * r.step_touchdown_ms + 0.2;
      const campaign::SeriesPoint* p = &r.series.back();
      for (const campaign::SeriesPoint& q : r.series)
        if (q.t_s >= t) {
          p = &q;
          break;
        }
      const campaign::SeriesPoint& p0 = r.series.front();
      for (int leg = 0; leg < 2; ++leg)
        moved_m[leg] = std::hypot(p->foot_x[leg] - p0.foot_x[leg], p->foot_y[leg] - p0.foot_y[leg]);
    }
    std::printf("soles moved 0.2 s after touchdown: left %.3f m, right %.3f m\n", moved_m[0],
                moved_m[1]);
    std::printf("%s R%d %.2f N·m from %.0f°: %s, %d step(s), decision %.0f ms, touchdown %.0f ms "
                "after the push's start, ends %s, standing baseline relearned %d (refused %d, last move %.3f N·m) -> %s\n",
                r.spec.controller.c_str(), r.spec.region, r.spec.magnitude_Nm, r.spec.from_deg,
                r.fallen ? "fell" : "stood", r.steps, r.step_decision_ms, r.step_touchdown_ms,
                r.returned_to_standing ? "standing" : "not standing", r.baseline_relearned,
                r.baseline_relearn_refused, r.baseline_relearn_shift_Nm, cfg.step_figure_dir.c_str());
    // The end state's parts (the sweep's return test, trial.hpp).
    std::printf("end: state %s (standing for %.2f s), feet %s, soles %.1f mm off their standing "
                "distance, tilt %.2f deg, turned %.0f deg, swings %.1f then %.1f deg%s\n",
                to_string(static_cast<BalanceState>(r.final_state)), r.standing_s,
                r.feet_down_at_end ? "down" : "not both down", 1e3 * r.feet_apart_error_m,
                r.end_tilt_deg, r.end_turn_deg, r.first_swing_deg, r.second_swing_deg,
                r.second_swing ? " (a second swing)" : "");
    return kExitOk;
  }

  if (cfg.sweep == "impulse") {
    const std::vector<campaign::SweepCell> cells = campaign::run_impulse_sweep(ctx);
    if (!root) return kExitOk;
    const nlohmann::json summary = campaign::sweep_summary(cfg, cells);
    std::cout << campaign::sweep_summary_text(summary);
    if (!cfg.plots_dir.empty())
      campaign::write_sweep_svgs(cfg.plots_dir, cells, cfg.sweep_duration_s);
    if (!cfg.json_out.empty()) {
      nlohmann::json out;
      out["config"] = {
          {"file", cfg.file},          {"sim", cfg.sim_yaml}, {"estimator", cfg.estimator_yaml},
          {"policy", cfg.policy_yaml}, {"seed", cfg.seed},    {"rate_hz", cfg.rate_hz}};
      out["sweep"] = summary;
      out["trials"] = nlohmann::json::array();
      for (const campaign::SweepCell& c : cells)
        for (const campaign::TrialResult& r : c.trials) {
          nlohmann::json row = campaign::trial_row(r);
          row["second_swing"] = r.second_swing;
          row["first_swing_deg"] = r.first_swing_deg;
          row["second_swing_deg"] = r.second_swing_deg;
          row["end_tilt_deg"] = r.end_tilt_deg;
          row["end_turn_deg"] = r.end_turn_deg;
          row["returned_to_standing"] = r.returned_to_standing;
          row["final_state"] = r.final_state;
          row["standing_s"] = r.standing_s;
          row["stance_at_end"] = r.stance_at_end;
          row["feet_down_at_end"] = r.feet_down_at_end;
          row["feet_apart_error_m"] = r.feet_apart_error_m;
          out["trials"].push_back(row);
        }
      std::ofstream f(cfg.json_out);
      if (!f) throw ConfigError(cfg.json_out, "--json", "cannot write");
      f << out.dump(1) << "\n";
    }
    return kExitOk;
  }

  const std::vector<campaign::TrialSpec> specs = campaign::make_trial_specs(cfg);
  const std::vector<campaign::TrialResult> results =
      campaign::run_trials(ctx, specs, cfg.threads, cfg.progress);
  if (!root) return kExitOk;

  const nlohmann::json summary = campaign::summarize(cfg, results);
  std::cout << campaign::summary_text(summary);

  nlohmann::json out;
  out["config"] = {
      {"file", cfg.file},
      {"sim", cfg.sim_yaml},
      {"estimator", cfg.estimator_yaml},
      {"classifier_reported", ctx.est.classifier == est::ClassifierKind::kRules ? "rules"
                              : ctx.est.classifier == est::ClassifierKind::kLda ? "lda"
                                                                                : "logistic"},
      {"trained_file", ctx.est.trained_file},
      {"seed", cfg.seed},
      {"trials", cfg.trials},
      {"quiet_trials", cfg.quiet_trials},
      {"rate_hz", cfg.rate_hz},
      {"onset_Nm", ctx.est.onset_Nm},
      {"onset_roll_Nm", ctx.est.onset_roll_Nm},
      {"onset_detector",
       ctx.est.onset_detector == est::OnsetDetector::kRampFit ? "ramp_fit" : "lead_lag"},
      {"imu_gyro_radps", ctx.est.imu_gyro_radps},
      {"imu_accel_mps2", ctx.est.imu_accel_mps2}};
  {
    // The IMU-only estimate's body (ImuTorqueModel): what its torques are made of.
    const est::ImuTorqueModel b = est::imu_torque_model(*ctx.model);
    out["config"]["imu_torque_model"] = {{"I_pitch_kgm2", b.I_pitch_kgm2},
                                         {"I_roll_kgm2", b.I_roll_kgm2},
                                         {"mgh_Nm", b.mgh_Nm},
                                         {"alpha_smoothing_s", ctx.est.imu_alpha_smoothing_s}};
  }
  out["summary"] = summary;
  out["trials"] = nlohmann::json::array();
  for (const campaign::TrialResult& r : results) out["trials"].push_back(campaign::trial_row(r));

  if (!cfg.plots_dir.empty()) {
    std::vector<std::string> names(ctx.est.channel_short.begin(),
                                   ctx.est.channel_short.begin() + ctx.est.current.n_channels);
    for (const campaign::TrialResult& r : results)
      if (r.spec.record && !r.spec.quiet && !r.series.empty())
        campaign::write_trial_svg(cfg.plots_dir + "/R" + std::to_string(r.spec.region) + ".svg", r,
                                  names);
  }
  if (!cfg.train_out.empty()) {
    // Every listed controller's trials, pooled: the classifier then sees the pushes as each
    // controller's response shapes them (a balancing controller moves the joints during the
    // window), and the thresholds cover every controller's quiet standing.
    const campaign::TrainingReport rep = campaign::train_from_trials(
        ctx.est, results, cfg.saturation_Nm, campaign::kThresholdMargin, cfg.magnitude_controllers);
    std::string mag_list;
    for (const std::string& c : cfg.magnitude_controllers)
      mag_list += (mag_list.empty() ? " --magnitude-controllers " : ",") + c;
    std::string ctl_list;
    for (const std::string& c : cfg.controllers) ctl_list += (ctl_list.empty() ? "" : ",") + c;
    char comment[512];
    std::snprintf(
        comment, sizeof comment,
        "Trained by: poise-campaign --config %s --trials %d --quiet-trials %d --seed %llu "
        "--controllers %s%s --train ... (%d pushes; quiet peaks: current %.4f N·m, roll %.4f "
        "N·m, imu %.3f x threshold)",
        cfg.file.c_str(), cfg.trials, cfg.quiet_trials, static_cast<unsigned long long>(cfg.seed),
        ctl_list.c_str(), mag_list.c_str(), rep.samples, rep.quiet_peak_current_Nm,
        rep.quiet_peak_current_roll_Nm, rep.quiet_peak_imu_ratio);
    est::save_trained_params(cfg.train_out, rep.params, comment);
    std::cout << "trained on " << rep.samples << " pushes -> " << cfg.train_out << "\n";
    out["training"] = {{"file", cfg.train_out},
                       {"samples", rep.samples},
                       {"onset_Nm", rep.params.onset_Nm},
                       {"onset_roll_Nm", rep.params.onset_roll_Nm},
                       {"imu_gyro_radps", rep.params.imu_gyro_radps},
                       {"imu_accel_mps2", rep.params.imu_accel_mps2}};
  }
  if (!cfg.json_out.empty()) {
    std::ofstream f(cfg.json_out);
    if (!f) throw ConfigError(cfg.json_out, "--json", "cannot write");
    f << out.dump(1) << "\n";
  }
  return kExitOk;
}

// The ranks' session, opened by main before anything else (MPI_Init takes argc and argv).
const poise::MpiSession* g_mpi = nullptr;

int run_cli(int argc, char** argv) { return run(argc, argv, *g_mpi); }

}  // namespace

int main(int argc, char** argv) {
  const poise::MpiSession mpi(&argc, &argv);
  g_mpi = &mpi;
  // Every rank fails alike; rank 0 says why.
  return poise::run_program("poise-campaign", run_cli, argc, argv, mpi.rank() == 0);
}
