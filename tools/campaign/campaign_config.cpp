#include "tools/campaign/campaign_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::campaign {
namespace {

namespace fs = std::filesystem;

// [min, max], each in [lo, hi].
std::array<double, 2> range(const yaml::Fields& f, const std::string& key, double lo, double hi) {
  if (!f.at(key).node().IsSequence() || f.at(key).size() != 2) f.fail(key, "must be [min, max]");
  const std::vector<double> r = f.numbers(key, 2, lo, hi);
  if (r[1] < r[0]) f.fail(key, "max below min");
  return {r[0], r[1]};
}

std::vector<std::string> split(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    std::stringstream ss(a);
    std::string item;
    while (std::getline(ss, item, ','))
      if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

const char* class_name(int c) {
  switch (c) {
    case 1:
      return "soft";
    case 2:
      return "medium";
    case 3:
      return "hard";
    default:
      return "none";
  }
}

std::string usage() {
  return "usage: poise-campaign --config FILE [--json OUT] [--trials N] [--quiet-trials N]\n"
         "                      [--seed N] [--regions R1,R2,...] [--magnitudes soft,medium,hard]\n"
         "                      [--controllers hold,...] [--threads N] [--plots DIR]\n"
         "                      [--train OUT.yaml] [--no-progress] [--fixed-points]\n"
         "                      [--sweep impulse [--sweep-iterations N] [--sweep-max-Nm X]\n"
         "                                       [--sweep-after-s S]]\n"
         "                      [--policy FILE] [--series] [--settle-s S] [--trained FILE]\n"
         "                      [--magnitude-controllers hold,...] [--after-push-s S]\n"
         "                      [--step-figure DIR --step-push R1:front:14 [--step-frame-s S]]\n"
         "                      [--step-oracle | --step-oracle-onset]\n"
         "  Runs seeded simulated pushes (trials spread round-robin over regions x magnitudes)\n"
         "  and quiet-standing trials; writes per-trial rows and summary tables to --json, SVG\n"
         "  plots of one trial per region to --plots, and with --train the classifier and\n"
         "  magnitude parameters learned from these trials, every --controllers entry's pooled\n"
         "  (docs/estimation.md). Each push lands\n"
         "  at a random point within its region's area (push_areas), or with --fixed-points at\n"
         "  the sim's one point per region. --series keeps every trial's time series in --json;\n"
         "  --settle-s overrides the sim's standing time before t = 0; --trained evaluates that\n"
         "  trained file instead of the estimator YAML's. The magnitude regression is fitted\n"
         "  per controller from its own trials (with two or more --controllers) and once pooled\n"
         "  for any other controller, from the trials of --magnitude-controllers (default: every\n"
         "  controller's); each trial's estimator uses its controller's. A --controllers entry\n"
         "  NAME@imu is controller NAME driven by the IMU-only estimate instead of the current\n"
         "  one, on the same pushes (the sweep reports NAME_current_over_imu). --after-push-s overrides how\n"
         "  long a pushed trial runs after its push starts (the extra events after a push are\n"
         "  counted within it). --sweep-after-s: how long a sweep or --step-figure trial runs after its\n"
         "  push starts (3 s; its end state is judged then).\n"
         "  --step-figure: one trial of the first --controllers entry,\n"
         "  pushed as --step-push says (region, front|back|left|right, peak N·m; half-sine\n"
         "  0.1 s at 1.5 s, the sweep's push), drawn as DIR/step_<push>.svg (capture point and\n"
         "  soles against time) and DIR/step_<push>_NN.png frames every --step-frame-s (0.05).\n"
         "  --step-oracle (a diagnostic): every capture step is driven by the simulator's true\n"
         "  centre of mass, its velocity, the pelvis's tilt and the soles instead of its estimate;\n"
         "  --step-oracle-onset also decides the step at every push's start.\n"
         "  Under mpirun (mpirun -np N poise-campaign ...) the trials are spread over the\n"
         "  ranks, --threads on each, and rank 0 writes what one process would.\n"
         "\n"
         "       poise-campaign --faults standard|SPEC[;SPEC...] --json OUT [--poised FILE]\n"
         "                      [--seeds N] [--seed N] [--controllers NAME] [--threads N]\n"
         "  Every fault (poised --fault's WHAT:KIND@T[+DUR][,OPTION], T from the scenario's\n"
         "  reference; a current-board burst's sigma_A in amps)\n"
         "  standing and 50 ms after a medium chest push, on --seeds seeds, against the same\n"
         "  trials without it, through poised's pipeline (--poised, default\n"
         "  config/tigerbot.yaml): detection time, falls, commands outside the limits,\n"
         "  recovery (docs/faults.md). One process: not under mpirun.\n";
}

CampaignConfig load_campaign_config(int argc, char** argv) {
  const CliArgs args(
      argc, argv,
      {.valued = {"--config", "--json", "--trials", "--quiet-trials", "--seed", "--regions", "--magnitudes",
       "--controllers", "--threads", "--plots", "--train", "--sweep", "--sweep-iterations",
       "--sweep-max-Nm", "--sweep-after-s", "--policy", "--settle-s", "--trained", "--magnitude-controllers",
       "--after-push-s", "--step-figure", "--step-push", "--step-frame-s"},
       .switches = {"--no-progress", "--fixed-points", "--series", "--step-oracle",
                    "--step-oracle-onset"}});
  CampaignConfig c;
  if (args.help()) {
    c.help = true;
    return c;
  }
  c.file = args.required("--config");
  const std::string& f = c.file;
  const yaml::Fields y = yaml::Fields::load(f);
  const fs::path dir = fs::path(f).parent_path();
  c.sim_yaml = y.file_path("sim");
  c.estimator_yaml = y.file_path("estimator");
  c.rate_hz = y.number("rate_hz", 50, 1000);
  const auto pt = range(y, "push_time_s", 0.6, 100);
  c.push_t_min_s = pt[0];
  c.push_t_max_s = pt[1];
  c.after_push_s = y.number("after_push_s", 0.5, 100);
  c.after_push_s = args.real("--after-push-s", c.after_push_s, 0.5, 100.0);
  c.quiet_trial_s = y.number("quiet_trial_s", 1, 3600);
  c.direction_jitter_deg = y.number("direction_jitter_deg", 0, 80);
  const auto d = range(y, "duration_s", 0.01, 1);
  c.duration_min_s = d[0];
  c.duration_max_s = d[1];
  const yaml::Fields m = y.map("magnitudes");
  for (int k = 0; k < kClasses; ++k) {
    const yaml::Fields mk = m.map(class_name(k + 1));
    c.sagittal_Nm[k] = range(mk, "sagittal_Nm", 0.01, 100);
    c.coronal_Nm[k] = range(mk, "coronal_Nm", 0.01, 100);
  }
  c.saturation_Nm = y.number("saturation_Nm", 0, 100);
  if (y.has("push_areas")) {
    const yaml::Fields a = y.map("push_areas");
    for (const auto& kv : a.node()) {
      const std::string name = kv.first.as<std::string>();
      int n = 0;
      if (name.size() < 2 || name[0] != 'R' || std::sscanf(name.c_str() + 1, "%d", &n) != 1 ||
          n < 1 || n > 10 || std::to_string(n) != name.substr(1))
        a.fail(name, "not one of R1..R10");
      const yaml::Fields area = a.map(name);
      area.known({"x", "y", "z"});
      static const char* const kAxes[3] = {"x", "y", "z"};
      for (std::size_t ax = 0; ax < 3; ++ax)
        if (area.has(kAxes[ax]))
          c.area_m[static_cast<std::size_t>(n - 1)][ax] = range(area, kAxes[ax], -0.2, 0.2);
    }
  }
  {
    const fs::path p = args.str("--policy", y.get<std::string>("policy", "../policy/poise.yaml"));
    c.policy_yaml = (p.is_absolute() ? p : (args.has("--policy") ? fs::path(p) : dir / p))
                        .lexically_normal()
                        .string();
  }
  c.sweep = args.str("--sweep", "");
  if (!c.sweep.empty() && c.sweep != "impulse")
    throw ConfigError("command line", "--sweep", "'" + c.sweep + "' is not impulse");
  c.sweep_iterations = static_cast<int>(args.integer("--sweep-iterations", 7, 1, 20));
  c.sweep_max_Nm = args.real("--sweep-max-Nm", 16.0, 0.1, 200.0);
  c.sweep_after_s = args.real("--sweep-after-s", c.sweep_after_s, 0.5, 100.0);

  c.trials = static_cast<int>(args.integer("--trials", 20, 0, 1000000));
  c.quiet_trials = static_cast<int>(args.integer("--quiet-trials", 1, 0, 100000));
  c.seed = static_cast<uint64_t>(args.integer("--seed", 1, 0, 1'000'000'000));
  c.threads = static_cast<int>(args.integer("--threads", 0, 0, 256));
  c.progress = !args.has("--no-progress");
  c.fixed_points = args.has("--fixed-points");
  c.all_series = args.has("--series");
  c.step_oracle = args.has("--step-oracle") || args.has("--step-oracle-onset");
  c.step_oracle_onset = args.has("--step-oracle-onset");
  c.settle_s = args.real("--settle-s", 0.0, 0.0, 600.0);
  c.trained_file = args.str("--trained", "");
  c.json_out = args.str("--json", "");
  c.plots_dir = args.str("--plots", "");
  c.train_out = args.str("--train", "");
  for (const std::string& r : split(args.all("--regions"))) {
    int n = 0;
    if (r.size() < 2 || (r[0] != 'R' && r[0] != 'r') || std::sscanf(r.c_str() + 1, "%d", &n) != 1 ||
        n < 1 || n > 10 || std::to_string(n) != r.substr(1))
      throw ConfigError("command line", "--regions", "'" + r + "' is not one of R1..R10");
    c.regions.push_back(n);
  }
  if (c.regions.empty()) c.regions = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  for (const std::string& s : split(args.all("--magnitudes"))) {
    int k = 0;
    for (int i = 1; i <= kClasses; ++i)
      if (s == class_name(i)) k = i;
    if (k == 0)
      throw ConfigError("command line", "--magnitudes", "'" + s + "' is not soft, medium or hard");
    c.classes.push_back(k);
  }
  if (c.classes.empty()) c.classes = {1, 2, 3};
  const std::vector<std::string> ctl = split(args.all("--controllers"));
  if (!ctl.empty()) c.controllers = ctl;
  c.magnitude_controllers = split(args.all("--magnitude-controllers"));
  for (const std::string& mc : c.magnitude_controllers)
    if (std::find(c.controllers.begin(), c.controllers.end(), mc) == c.controllers.end())
      throw ConfigError("command line", "--magnitude-controllers",
                        "'" + mc + "' is not one of --controllers");
  c.step_figure_dir = args.str("--step-figure", "");
  if (!c.step_figure_dir.empty()) {
    const std::string push = args.required("--step-push");
    char side[16] = {0};
    int region = 0;
    double Nm = 0;
    if (std::sscanf(push.c_str(), "R%d:%15[a-z]:%lf", &region, side, &Nm) != 3 || region < 1 ||
        region > 10 || !(Nm > 0 && Nm <= 200))
      throw ConfigError("command line", "--step-push",
                        "'" + push + "' is not REGION:DIRECTION:N·m, e.g. R1:front:14");
    const std::string from = side;
    const bool coronal = region == 9 || region == 10;
    if (coronal ? (from != "left" && from != "right") : (from != "front" && from != "back"))
      throw ConfigError("command line", "--step-push",
                        "'" + from + "': R9 and R10 are pushed from the left or right, the others from "
                        "the front or back");
    c.step_region = region;
    c.step_Nm = Nm;
    c.step_from_deg = from == "front" ? 0 : from == "back" ? 180 : from == "left" ? 90 : 270;
    c.step_frame_s = args.real("--step-frame-s", 0.05, 0.005, 1.0);
  }
  if (c.json_out.empty() && c.train_out.empty() && c.plots_dir.empty() &&
      c.step_figure_dir.empty())
    throw ConfigError("command line", "--json",
                      "nothing to write: give --json, --plots or --train");
  return c;
}

}  // namespace poise::campaign
