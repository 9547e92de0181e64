#include "tools/ga/steps_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "drivers/sim/push_spec.hpp"
#include "estimators/push/estimator_config.hpp"
#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/step_table.hpp"
#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"
#include "tools/ga/convergence_trace.hpp"
#include "tools/ga/pagmo_optimiser.hpp"
#include "tools/ga/sim_step_problem.hpp"
#include "tools/ga/steps_config.hpp"

namespace poise::ga {

namespace {

constexpr const char* kWhere = "command line";

// What --only names a cell by: the chest's direction, or the side group.
std::string only_name(const policy::StepSlot& slot) {
  if (!slot.side) return slot.name();
  return slot.group == policy::CoronalGroup::kShoulder ? "side_shoulder" : "side_knee";
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw ConfigError(path, "--out", "cannot open for writing");
    f << text;
    if (!f) throw std::runtime_error(tmp + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

std::string swing_text(const SimStepProblem::One& r) {
  if (r.fallen) return "";
  char t[128];
  std::snprintf(t, sizeof t, ", swings %.1f then %.1f deg%s, ends tilted %.1f deg",
                r.first_swing_deg, r.second_swing_deg, r.second_swing ? " (a second swing)" : "",
                r.end_tilt_deg);
  return t;
}

void print_outcome(const StepCell& cell, const SimStepProblem& p, const policy::StepAnswer& a) {
  for (std::size_t i = 0; i < cell.pushes.size(); ++i) {
    const SimStepProblem::One r = p.run(a, cell.pushes[i]);
    std::cout << "    " << cell.push_text[i] << ": objective " << r.objective
              << (r.fallen ? " falls" : " stands") << (r.stance ? ", in the stance" : "")
              << (r.triggered ? ", decided at " + std::to_string(r.decision_ms) + " ms"
                              : ", no step")
              << (r.rise_ms >= 0 ? ", rise " + std::to_string(r.rise_ms) + " ms" : "")
              << swing_text(r) << "\n";
  }
}

}  // namespace

std::string steps_usage() {
  return "  poise-ga steps --config STEPS.yaml --out TABLE.yaml [--evals N] [--seed S]\n"
         "                 [--threads T] [--only front,behind,side_shoulder,side_knee]\n"
         "                 [--start TABLE.yaml]\n"
         "  poise-ga steps --config STEPS.yaml --check TABLE.yaml [--threads T]\n"
         "    the step table's answers (docs/ga.md, \"poise-ga steps\"); --check scores a table;\n"
         "    --start: each answer's first candidate is that table's answer for its direction\n";
}

StepsOptions parse_steps_options(const std::vector<std::string>& args) {
  const CliArgs a(
      args, {.valued = {"--config", "--out", "--evals", "--seed", "--threads", "--only", "--check",
                             "--start"},
             .switches = {}});
  StepsOptions o;
  if (a.help()) {
    o.help = true;
    return o;
  }
  o.config_path = a.required("--config");
  o.check_path = a.str("--check", "");
  o.start_path = a.str("--start", "");
  if (o.check_path.empty()) o.out_path = a.required("--out");
  if (a.has("--evals"))
    o.evals = static_cast<std::uint64_t>(a.integer("--evals", 0, 1, 1'000'000'000));
  if (a.has("--seed"))
    o.seed =
        static_cast<std::uint64_t>(a.integer("--seed", 0, 1, std::numeric_limits<int64_t>::max()));
  o.threads = static_cast<std::size_t>(a.integer("--threads", 1, 1, 64));
  for (const std::string& d : a.list("--only")) {
    if (d != "front" && d != "behind" && d != "side_shoulder" && d != "side_knee")
      throw ConfigError(kWhere, "--only",
                        "'" + d + "' is not front, behind, side_shoulder or side_knee");
    o.only.push_back(d);
  }
  return o;
}

int run_steps(const StepsOptions& o) {
  const StepsConfig cfg = load_steps_config(o.config_path);
  if (!o.check_path.empty()) {
    const policy::StepTable table = policy::load_step_table(o.check_path, cfg.pj);
    for (const StepCell& cell : cfg.cells) {
      StepProblemSettings s = cfg.s;
      s.slot = cell.slot;
      s.trigger_radps = table.trigger_radps;
      s.early_radps = table.early_radps;
      s.trigger_window_s = table.trigger_window_s;
      SimStepProblem p(cfg.sim, cell.pushes, cfg.joints, s, cfg.est, cfg.pj, cfg.policy, o.threads);
      // Each push meets the table's answer for the rise time it makes, as in the policy.
      std::cout << cell.slot.name() << ":\n";
      for (std::size_t i = 0; i < cell.pushes.size(); ++i) {
        const SimStepProblem::One r = p.run_table(table, cell.pushes[i]);
        std::cout << "    " << cell.push_text[i] << ": objective " << r.objective
                  << (r.fallen ? " falls" : " stands") << (r.stance ? ", in the stance" : "")
                  << (r.triggered ? ", decided at " + std::to_string(r.decision_ms) + " ms"
                                  : ", no step")
                  << (r.rise_ms >= 0 ? ", rise " + std::to_string(r.rise_ms) + " ms" : "")
              << swing_text(r) << "\n";
      }
    }
    return 0;
  }
  const std::uint64_t evals = o.evals ? o.evals : cfg.evals;
  const std::uint64_t seed = o.seed ? o.seed : cfg.seed;
  policy::StepTable table;
  if (std::filesystem::exists(o.out_path)) table = policy::load_step_table(o.out_path, cfg.pj);
  table.trigger_radps = cfg.s.trigger_radps;
  table.early_radps = cfg.s.early_radps;
  table.trigger_window_s = cfg.s.trigger_window_s;
  std::ostringstream head;
  head.precision(4);
  head << "# Step answers found by poise-ga steps in the simulated robot (docs/ga.md), in the\n"
       << "# policy's step table format (docs/policy.md, \"Step answers\"), by CMA-ES; per answer:\n";
  // The old header's line of each answer this run leaves as it was ("#   <direction> ..."), kept.
  std::vector<std::string> kept_lines;
  if (std::filesystem::exists(o.out_path)) {
    std::ifstream old(o.out_path);
    for (std::string line; std::getline(old, line);) {
      if (line.rfind("#   ", 0) != 0) continue;
      const std::string dir = line.substr(4, line.find(' ', 4) - 4);
      bool redone = false;
      for (const StepCell& cell : cfg.cells)
        redone = redone || (dir == only_name(cell.slot) &&
                            (o.only.empty() || std::find(o.only.begin(), o.only.end(), dir) !=
                                                   o.only.end()));
      if (!redone) kept_lines.push_back(line);
    }
  }
  for (const std::string& line : kept_lines) head << line << "\n";
  for (std::size_t ci = 0; ci < cfg.cells.size(); ++ci) {
    const StepCell& cell = cfg.cells[ci];
    if (!o.only.empty() &&
        std::find(o.only.begin(), o.only.end(), only_name(cell.slot)) == o.only.end())
      continue;
    if (cell.slot.side && cell.slot.from != policy::CoronalSide::kFromLeft)
      throw ConfigError(cfg.file, "answers[" + std::to_string(ci) + "].direction",
                        "side answers are found for from_left (the table mirrors them for the "
                        "right); from_right is for --check");
    StepProblemSettings s = cfg.s;
    s.slot = cell.slot;
    s.lunge_start = cell.lunge_start;
    s.rise_min_s = cell.rise_min_s;
    s.rise_max_s = cell.rise_max_s;
    if (!o.start_path.empty()) {
      policy::StepTable from = policy::load_step_table(o.start_path, cfg.pj);
      const policy::StepAnswer* a = cell.slot.answer(from, cell.rise_min_s);
      if (!a) a = &cell.slot.of(from)[0];
      if (!a->present)
        throw ConfigError(o.start_path, "answers",
                          "no answer for " + cell.slot.name() + " to start from");
      if (a->n_keys != 4)
        throw ConfigError(o.start_path, "answers", "a start answer must have 4 keys");
      SimStepProblem shape(cfg.sim, cell.pushes, cfg.joints, s, cfg.est, cfg.pj, cfg.policy, 1);
      s.x_start = shape.parameters(*a);
    }
    SimStepProblem problem(cfg.sim, cell.pushes, cfg.joints, s, cfg.est, cfg.pj, cfg.policy,
                           o.threads);
    ConvergenceTrace trace(evals);
    const auto t0 = std::chrono::steady_clock::now();
    const OptimiseResult r = run_pagmo(PagmoAlgorithm::kCmaes, cfg.cmaes_population, seed,
                                       problem, trace, cfg.cmaes_sigma0, cfg.cmaes_initial_sample);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::vector<double> best(r.best_x.data(), r.best_x.data() + r.best_x.size());
    const policy::StepAnswer a = problem.answer(best);
    // Into the table with the band the policy plays it for (table_rise_s), in place of every
    // answer of the same direction whose band overlaps it.
    policy::StepAnswer stored = a;
    stored.rise_min_s = cell.table_rise_min_s, stored.rise_max_s = cell.table_rise_max_s;
    policy::StepAnswers& list = cell.slot.of(table);
    policy::StepAnswers kept{};
    int n = 0;
    for (const policy::StepAnswer& e : list)
      if (e.present && !(e.rise_min_s < stored.rise_max_s && stored.rise_min_s < e.rise_max_s))
        kept[n++] = e;
    if (n == policy::kMaxAnswers) throw ConfigError(o.out_path, "answers", "no free slot");
    kept[n] = stored;
    list = kept;
    policy::mirror_side_answers(table, cfg.pj);  // from the right: the new left one's mirror
    const StepOutcome out = problem.simulate(best);
    std::cout << cell.slot.name() << ": objective " << out.objective << ", " << out.fallen
              << " of " << cell.pushes.size() << " fall, " << out.stance_at_end
              << " end in the stance, " << r.evaluations << " evaluations, " << wall_s << " s\n";
    print_outcome(cell, problem, a);
    head << "#   " << cell.slot.name() << " rise [" << cell.table_rise_min_s << ", "
         << cell.table_rise_max_s << ") s (in the optimiser [" << cell.rise_min_s << ", "
         << cell.rise_max_s << ")): objective " << out.objective << " over";
    for (const std::string& p : cell.push_text) head << " " << p;
    head << " (" << out.fallen << " fall, " << out.stance_at_end << " end in the stance; "
         << cfg.file << ", " << evals << " evaluations, seed " << seed
         << (s.closed_loop ? ", closed loop" : "")
         << ")\n";
  }
  const std::string text = policy::step_table_yaml(table, cfg.pj, head.str());
  const std::string check = o.out_path + ".check";
  write_atomically(check, text);
  policy::load_step_table(check, cfg.pj);  // throws if the policy cannot read it
  std::filesystem::rename(check, o.out_path);
  return 0;
}

}  // namespace poise::ga
