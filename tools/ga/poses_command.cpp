#include "tools/ga/poses_command.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <unistd.h>

#include <limits>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "estimators/model/robot_model.hpp"
#include "policy/balance/pose_table.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/ga/convergence_trace.hpp"
#include "tools/ga/pagmo_optimiser.hpp"
#include "tools/ga/policy_table_entry.hpp"
#include "tools/ga/poses_config.hpp"
#include "tools/ga/progress_bar.hpp"
#include "tools/ga/thesis_ga.hpp"
#include "tools/ga/thread_evaluator.hpp"

namespace poise::ga {

namespace {

constexpr const char* kWhere = "command line";

// Forwards to a problem and counts its evaluations for the progress bar.
class CountedProblem final : public Problem {
 public:
  CountedProblem(Problem& inner, ProgressBar& bar) : inner_(inner), bar_(bar) {}
  std::string name() const override { return inner_.name(); }
  std::size_t dimension() const override { return inner_.dimension(); }
  const Eigen::VectorXd& lower() const override { return inner_.lower(); }
  const Eigen::VectorXd& upper() const override { return inner_.upper(); }
  void prepare(std::size_t workers) override { inner_.prepare(workers); }
  std::vector<double> initial_guess() const override { return inner_.initial_guess(); }
  double evaluate(std::span<const double> x, std::uint64_t id, std::size_t w) const override {
    const double f = inner_.evaluate(x, id, w);
    bar_.add();
    return f;
  }

 private:
  Problem& inner_;
  ProgressBar& bar_;
};

nlohmann::json outcome_json(const PoseOutcome& o) {
  return {{"objective", o.objective},           {"fallen", o.fallen},
          {"sim_fault", o.sim_fault},           {"gyro_rms_radps", o.gyro_rms_radps},
          {"mean_current_A", o.mean_current_A}, {"max_tilt_deg", o.max_tilt_deg}};
}

// One cell, start to end. `evaluator` is used by the thesis GA only.
nlohmann::json run_cell(const PosesConfig& cfg, std::size_t cell_index, const std::string& algo,
                        std::uint64_t evals, std::uint64_t seed, BatchEvaluator& evaluator,
                        ProgressBar& bar) {
  const PoseCell& cell = cfg.cells[cell_index];
  SimPoseProblem problem(cfg.sim, cell.spec, cfg.joints, cfg.timeline, cfg.score);
  CountedProblem counted(problem, bar);
  ConvergenceTrace trace(evals);
  const std::uint64_t cell_seed = seed + cell_index;
  const OptimiseResult r =
      algo == "thesis"
          ? run_thesis_ga(ThesisGaConfig{}, cell_seed, counted, evaluator, trace)
          : run_pagmo(*parse_pagmo_algorithm(algo),
                      algo == "cmaes" ? cfg.cmaes_population : ThesisGaConfig{}.population,
                      cell_seed, counted, trace, cfg.cmaes_sigma0,
                      algo == "cmaes" ? cfg.cmaes_initial_sample : 0);
  const std::vector<double> best(r.best_x.data(), r.best_x.data() + r.best_x.size());
  const PoseOutcome outcome = problem.simulate(best);
  const PoseOutcome standing = problem.simulate(problem.standing());
  nlohmann::json q = nlohmann::json::object();
  for (std::size_t i = 0; i < cfg.joints.size(); ++i) q[cfg.joints[i].name] = best[i];
  nlohmann::json out = outcome_json(outcome);
  out["name"] = cell.name;
  out["push"] = cell.push;
  out["entry"] = {{"group", cell.entry.group},
                  {"direction", cell.entry.direction},
                  {"magnitude", cell.entry.magnitude}};
  out["evaluations"] = r.evaluations;
  out["standing"] = outcome_json(standing);
  out["q_rad"] = q;
  out["best_so_far"] = trace.best_so_far();
  return out;
}

// A number of a cell's record; JSON keeps NaN (a fall before the settling window leaves the
// window's means undefined) as null.
double num(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; }

// The run's record beside the table (OUT.run.json): the settings that must match for --resume
// and every finished cell's outcome and pose at full precision.
std::string record_path(const PosesOptions& o) { return o.out_path + ".run.json"; }

nlohmann::json run_settings(const PosesConfig& cfg, const std::string& algo, std::uint64_t evals,
                            std::uint64_t seed) {
  nlohmann::json s = {{"algo", algo}, {"evals_per_cell", evals}, {"seed", seed}};
  if (algo == "cmaes") {
    s["cmaes_population"] = cfg.cmaes_population;
    s["cmaes_sigma0"] = cfg.cmaes_sigma0;
    if (cfg.cmaes_initial_sample > cfg.cmaes_population) {
      s["cmaes_initial_sample"] = cfg.cmaes_initial_sample;
    }
  }
  return s;
}

// Writes through a temporary file and a rename: a reader never sees half a file.
void write_atomically(const std::string& path, const std::string& text, const char* flag) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw ConfigError(path, flag, "cannot open for writing");
    f << text;
    if (!f) throw std::runtime_error(tmp + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

// The table in the policy's own format (policy::pose_table_yaml), so that config/policy/
// poise.yaml can name it: the base table with the finished cells' entries replaced. Read back
// through the policy's loader before it replaces the old file.
void write_table(const PosesOptions& o, const PosesConfig& cfg, const std::string& algo,
                 std::uint64_t evals, std::uint64_t seed,
                 const std::map<std::string, nlohmann::json>& done) {
  policy::PoseTable table = cfg.base_table;
  std::ostringstream head;
  head.precision(4);
  head << "# Balancing poses found by poise-ga poses in the simulated robot (docs/ga.md), in the\n"
       << "# policy's pose table format (docs/policy.md); load with config/policy/poise.yaml's\n"
       << "# pose_table. config " << cfg.file << ", " << run_settings(cfg, algo, evals, seed).dump()
       << "\n# Entries not listed below are the base table's (" << cfg.base_table_path << ").\n";
  nlohmann::json record = {{"generator", "poise-ga poses"},
                           {"config", cfg.file},
                           {"base_table", cfg.base_table_path},
                           {"settings", run_settings(cfg, algo, evals, seed)},
                           {"cells", nlohmann::json::array()}};
  for (const PoseCell& cell : cfg.cells) {
    const auto it = done.find(cell.name);
    if (it == done.end()) continue;
    const nlohmann::json& c = it->second;
    std::vector<double> q;
    for (const PoseJoint& j : cfg.joints) q.push_back(num(c["q_rad"][j.name]));
    set_table_entry(table, cfg.policy_joints, cell.entry, cfg.joints, q);
    head << "#   " << cell.name << " (" << cell.push << "): objective " << num(c["objective"])
         << (c["fallen"].get<bool>() ? " (falls)" : "") << ", standing pose "
         << num(c["standing"]["objective"])
         << (c["standing"]["fallen"].get<bool>() ? " (falls)" : "") << ", "
         << c["evaluations"].get<std::uint64_t>() << " evaluations\n";
    record["cells"].push_back(c);
  }
  const std::string text = head.str() + policy::pose_table_yaml(table, cfg.policy_joints);
  write_atomically(record_path(o), record.dump(1) + "\n", "--out");
  const std::string check = o.out_path + ".check";
  write_atomically(check, text, "--out");
  {
    const model::RobotModel robot = model::load_robot_model(cfg.sim.robot.file);
    policy::load_pose_table(check, cfg.policy_joints, &robot);  // throws if the policy cannot
  }
  std::filesystem::rename(check, o.out_path);
}

// Cells already done by an equal earlier run (same settings), from OUT.run.json.
std::map<std::string, nlohmann::json> load_done(const PosesOptions& o, const PosesConfig& cfg,
                                                const std::string& algo, std::uint64_t evals,
                                                std::uint64_t seed) {
  std::map<std::string, nlohmann::json> done;
  const std::string path = record_path(o);
  if (!o.resume || !std::filesystem::exists(path)) return done;
  nlohmann::json record;
  try {
    std::ifstream f(path);
    record = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path, "--resume", std::string("cannot read the run record: ") + e.what());
  }
  if (record.value("settings", nlohmann::json()) != run_settings(cfg, algo, evals, seed)) {
    throw ConfigError(path, "--resume",
                      "was written with other settings (" +
                          record.value("settings", nlohmann::json()).dump() +
                          "); remove it or match them");
  }
  for (const nlohmann::json& c : record.value("cells", nlohmann::json::array())) {
    if (!c.contains("name") || !c.contains("q_rad")) {
      throw ConfigError(path, "--resume", "a cell without name or q_rad");
    }
    for (const PoseJoint& j : cfg.joints) {
      if (!c["q_rad"].contains(j.name)) {
        throw ConfigError(path, "--resume", "cell " + c["name"].dump() + " lacks " + j.name);
      }
    }
    done[c["name"].get<std::string>()] = c;
  }
  return done;
}

}  // namespace

std::string poses_usage() {
  return "usage: poise-ga poses --config FILE --out POSES.yaml [--algo thesis|cmaes|sga|de|pso] "
         "[--evals N] [--seed S] [--settle-s S] [--cmaes-sigma0 F] "
         "[--cmaes-population L] [--cmaes-initial-sample N] [--cells a,b,...] [--threads T] "
         "[--resume] "
         "[--no-progress] [--json TRACES.json]\n";
}

PosesOptions parse_poses_options(const std::vector<std::string>& args) {
  const CliArgs a(args, {.valued = {"--config", "--out", "--json", "--algo", "--evals", "--seed",
                                    "--settle-s", "--cmaes-sigma0", "--cmaes-population",
                                    "--cmaes-initial-sample", "--threads", "--cells"},
                         .switches = {"--resume", "--no-progress"}});
  PosesOptions o;
  if (a.help()) {
    o.help = true;
    return o;
  }
  o.config_path = a.required("--config");
  o.out_path = a.required("--out");
  o.json_path = a.str("--json", "");
  o.resume = a.has("--resume");
  o.progress = !a.has("--no-progress");
  if (a.has("--algo")) {
    const std::string v = a.str("--algo", "");
    if (v != "thesis" && !parse_pagmo_algorithm(v)) {
      throw ConfigError(kWhere, "--algo", "unknown algorithm '" + v + "' (thesis cmaes sga de pso)");
    }
    o.algo = v;
  }
  if (a.has("--evals")) o.evals = static_cast<std::uint64_t>(a.integer("--evals", 0, 1, 1'000'000'000));
  if (a.has("--seed")) {
    o.seed = static_cast<std::uint64_t>(
        a.integer("--seed", 0, 0, std::numeric_limits<int64_t>::max()));
  }
  if (a.has("--settle-s")) o.settle_s = a.real("--settle-s", 0.0, 0.0, 60.0);
  if (a.has("--cmaes-sigma0")) {
    o.cmaes_sigma0 = a.real("--cmaes-sigma0", 0.0, 0.0, 1.0);
    if (!(*o.cmaes_sigma0 > 0.0)) {
      throw ConfigError(kWhere, "--cmaes-sigma0", "must be in (0, 1]");
    }
  }
  if (a.has("--cmaes-population"))
    o.cmaes_population = static_cast<std::size_t>(a.integer("--cmaes-population", 0, 5, 1000));
  if (a.has("--cmaes-initial-sample")) {
    o.cmaes_initial_sample =
        static_cast<std::size_t>(a.integer("--cmaes-initial-sample", 0, 0, 100000));
  }
  o.threads = static_cast<std::size_t>(a.integer("--threads", static_cast<int64_t>(o.threads), 0, 1024));
  o.cells = a.list("--cells");
  return o;
}

int run_poses(const PosesOptions& o, const MpiSession& mpi) {
  PosesConfig cfg = load_poses_config(o.config_path);
  if (o.settle_s) cfg.sim.settle_s = *o.settle_s;
  if (o.cmaes_sigma0) cfg.cmaes_sigma0 = *o.cmaes_sigma0;
  if (o.cmaes_population) cfg.cmaes_population = *o.cmaes_population;
  if (o.cmaes_initial_sample) cfg.cmaes_initial_sample = *o.cmaes_initial_sample;
  const std::string algo = o.algo.value_or(cfg.algo);
  const std::uint64_t evals = o.evals.value_or(cfg.evals);
  if (cfg.cmaes_initial_sample > evals) {
    throw ConfigError(o.cmaes_initial_sample ? kWhere : cfg.file, "cmaes_initial_sample",
                      "must not exceed the evaluations per cell");
  }
  const std::uint64_t seed = o.seed.value_or(cfg.seed);
  if (evals < ThesisGaConfig{}.population || evals > 10000000) {
    throw ConfigError(o.evals ? kWhere : cfg.file, o.evals ? "--evals" : "evals",
                      "must be in 50..1e7 (at least one population)");
  }
  std::set<std::string> wanted(o.cells.begin(), o.cells.end());
  for (const std::string& name : wanted) {
    bool known = false;
    for (const PoseCell& c : cfg.cells) known = known || c.name == name;
    if (!known) throw ConfigError(kWhere, "--cells", "no cell '" + name + "' in " + cfg.file);
  }

  std::map<std::string, nlohmann::json> done = load_done(o, cfg, algo, evals, seed);
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < cfg.cells.size(); ++i) {
    const std::string& name = cfg.cells[i].name;
    if ((wanted.empty() || wanted.count(name)) && !done.count(name)) pending.push_back(i);
  }
  const bool root = mpi.rank() == 0;
  if (root && !done.empty()) {
    std::cerr << "poise-ga poses: resuming, " << done.size() << " cell(s) already in " << o.out_path
              << "\n";
  }

  ThreadEvaluator threads(o.threads);
  std::unique_ptr<MpiEvaluator> mpi_evaluator;
  if (mpi.active()) mpi_evaluator = std::make_unique<MpiEvaluator>(mpi, threads);
  BatchEvaluator& evaluator =
      mpi_evaluator ? static_cast<BatchEvaluator&>(*mpi_evaluator) : threads;

  std::mutex mutex;  // guards `done` and the table file
  nlohmann::json traces = nlohmann::json::array();
  const auto finish = [&](nlohmann::json cell) {
    const std::lock_guard lock(mutex);
    traces.push_back({{"name", cell["name"]}, {"best_so_far", cell["best_so_far"]}});
    cell.erase("best_so_far");
    // The key first: nlohmann::json::operator= takes its argument by value, and C++17 sequences
    // the right operand (the move) before the left.
    const std::string name = cell["name"].get<std::string>();
    done[name] = std::move(cell);
    if (root) write_table(o, cfg, algo, evals, seed, done);
  };

  const auto t0 = std::chrono::steady_clock::now();
  if (algo == "thesis") {
    ProgressBar bar(pending.size() * evals, o.progress && root && isatty(2));
    for (std::size_t n = 0; n < pending.size(); ++n) {
      bar.set_label("cell " + std::to_string(n + 1) + "/" + std::to_string(pending.size()) + " " +
                    cfg.cells[pending[n]].name);
      finish(run_cell(cfg, pending[n], algo, evals, seed, evaluator, bar));
    }
  } else {
    // Cells over ranks, then over this rank's threads.
    std::vector<std::size_t> mine;
    for (std::size_t n = 0; n < pending.size(); ++n) {
      if (static_cast<int>(n % static_cast<std::size_t>(mpi.size())) == mpi.rank()) {
        mine.push_back(pending[n]);
      }
    }
    ProgressBar bar(mine.size() * evals, o.progress && root && isatty(2));
    bar.set_label(std::to_string(mine.size()) + " cell(s) on " + std::to_string(threads.workers()) +
                  " thread(s)" +
                  (mpi.size() > 1 ? ", rank 0 of " + std::to_string(mpi.size()) : ""));
    std::vector<nlohmann::json> results(mine.size());
    tbb::task_arena arena(static_cast<int>(threads.workers()));
    ThreadEvaluator serial(1);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, mine.size(), [&](std::size_t k) {
        results[k] = run_cell(cfg, mine[k], algo, evals, seed, serial, bar);
        if (!mpi.active()) finish(results[k]);
      });
    });
    if (mpi.active()) {
      std::string packed = nlohmann::json(results).dump();
      for (const std::string& part : mpi.gather_to_root(packed)) {
        for (auto& cell : nlohmann::json::parse(part)) finish(std::move(cell));
      }
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!root) return kExitOk;
  if (pending.empty()) write_table(o, cfg, algo, evals, seed, done);
  if (!o.json_path.empty()) {
    nlohmann::json out = {
        {"command", "poses"},
        {"config", cfg.file},
        {"algo", algo},
        {"evals_per_cell", evals},
        {"seed", seed},
        {"cells", traces},
        {"parallel", {{"ranks", mpi.size()}, {"threads", threads.workers()}, {"wall_s", wall_s}}}};
    std::ofstream f(o.json_path);
    if (!f) throw ConfigError(o.json_path, "--json", "cannot open for writing");
    f << out.dump(1) << '\n';
  }
  std::cout << "poise-ga poses: " << pending.size() << " cell(s) optimised (" << algo << ", "
            << evals << " evals each) in " << wall_s << " s; table " << o.out_path << "\n";
  for (const PoseCell& cell : cfg.cells) {
    const auto it = done.find(cell.name);
    if (it == done.end()) continue;
    std::cout << "  " << cell.name << ": objective " << num(it->second["objective"])
              << (it->second["fallen"].get<bool>() ? " (falls)" : "") << ", standing pose "
              << num(it->second["standing"]["objective"])
              << (it->second["standing"]["fallen"].get<bool>() ? " (falls)" : "") << "\n";
  }
  return kExitOk;
}

}  // namespace poise::ga
