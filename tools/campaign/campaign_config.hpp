#pragma once
// What a push campaign runs (poise-campaign, docs/estimation.md): the simulated robot, the
// estimator, and how trials are drawn. Loaded from a campaign YAML (config/estimators/
// tigerbot_campaign.yaml) and the command line, which overrides it. Not RT.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace poise::campaign {

inline constexpr int kClasses = 3;            // soft, medium, hard
const char* class_name(int magnitude_class);  // 1 soft, 2 medium, 3 hard

struct CampaignConfig {
  bool help = false;  // --help: print the usage, nothing else
  std::string file;
  std::string sim_yaml, estimator_yaml;  // resolved paths

  double rate_hz = 1000;  // the loop: one estimator and controller step a cycle
  double push_t_min_s = 1.0, push_t_max_s = 1.5;  // push start, from the run's start
  double after_push_s = 1.5;                      // the trial runs this long after the push starts
  double quiet_trial_s = 10.0;                    // a quiet-standing trial's length (no push)
  double direction_jitter_deg = 20.0;  // around front/back (sagittal) or left/right (coronal)
  double duration_min_s = 0.08, duration_max_s = 0.12;
  // Peak torque about the feet drawn uniformly within the class's range, per plane. Unit: [N·m]
  std::array<std::array<double, 2>, kClasses> sagittal_Nm{{{1.0, 2.0}, {3.5, 5.0}, {6.0, 7.0}}};
  std::array<std::array<double, 2>, kClasses> coronal_Nm{{{1.0, 2.0}, {3.5, 5.0}, {6.0, 7.0}}};
  double saturation_Nm = 5.0;  // above this the standing robot's feet tip (docs/sim.md):
                               // magnitude error is measured only below it
  // Where within each region a push lands: the offset from the sim's point for the region, in
  // its link's frame, drawn uniformly in [lo, hi] per axis (x, y, z) for every trial.
  // [region − 1][axis] = {lo, hi}. Unit: [m]
  std::array<std::array<std::array<double, 2>, 3>, 10> area_m{};
  bool fixed_points = false;  // --fixed-points: every push at the sim's point (no offset)
  double settle_s = 0;        // --settle-s: the sim's standing time before t = 0 (0: the sim's)
  std::string trained_file;   // --trained: instead of the estimator YAML's trained_file
  // --magnitude-controllers: whose trials fit the magnitude regression (empty: every one).
  std::vector<std::string> magnitude_controllers;
  bool all_series = false;  // --series: every trial's time series into --json (analysis)

  // From the command line.
  int trials = 0;        // pushed trials, spread round-robin over regions × classes
  int quiet_trials = 0;  // quiet-standing trials (false alarms)
  uint64_t seed = 1;
  std::vector<int> regions;  // 1..10
  std::vector<int> classes;  // 1..3
  std::vector<std::string> controllers{"hold"};
  int threads = 0;  // 0: all cores
  bool progress = true;
  std::string json_out, plots_dir, train_out;

  // The policy's settings (campaign YAML `policy:`, default ../policy/poise.yaml).
  std::string policy_yaml;
  // --sweep impulse (impulse_sweep.hpp): bisection over the push's peak torque about the feet.
  std::string sweep;              // "" or "impulse"
  int sweep_iterations = 7;       // bisection steps after trying the cap
  double sweep_max_Nm = 16.0;     // the cap
  double sweep_duration_s = 0.1;  // half-sine length of every sweep push
  // The trial runs this long after the push starts (--sweep-after-s; also --step-figure's). Its
  // end state is judged then: after a step the robot is back in the stance 0.9-1.7 s after the
  // push, so 3 s leaves 1.3-2.1 s of standing to watch; a longer trial watches it longer.
  double sweep_after_s = 3.0;
  double sweep_swing_deg = 1.0;   // a second swing beyond this (and 20 % of the first) counts
  // --step-figure DIR --step-push R1:front:14 (step_figure.hpp): one trial of the first
  // controller drawn as the capture point and the feet against time (SVG) and as PNG frames.
  std::string step_figure_dir;
  int step_region = 1;
  double step_from_deg = 0, step_Nm = 0;
  double step_frame_s = 0.05;  // --step-frame-s: one PNG frame every this long
  // --step-oracle: a diagnostic, not a controller. The capture step of every controller that has
  // one is given the simulator's true centre of mass, its velocity, the pelvis's tilt and the
  // soles (CaptureStep::set_truth) instead of its own estimate: what the same planner and swing
  // can catch with a perfect state and no detection delay.
  bool step_oracle = false;
  // --step-oracle-onset (with --step-oracle): the step is also decided at the push's start, for
  // every push: no detection delay at all.
  bool step_oracle_onset = false;
};

// Reads the YAML, then applies the command line (argv). Throws ConfigError.
CampaignConfig load_campaign_config(int argc, char** argv);

std::string usage();

}  // namespace poise::campaign
