#include "tools/ga/bench_command.hpp"

#include <limits>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"

namespace poise::ga {

namespace {

constexpr const char* kWhere = "command line";

std::vector<std::uint64_t> checkpoints(std::uint64_t evals, std::size_t points) {
  std::vector<std::uint64_t> out;
  for (std::size_t k = 1; k <= points; ++k) {
    const std::uint64_t e = (evals * k + points - 1) / points;
    if (e >= 1 && (out.empty() || e > out.back())) out.push_back(e);
  }
  return out;
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Sample standard deviation (n - 1); 0 for a single run.
double std_of(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace

std::string bench_usage() {
  return "usage: poise-ga bench --function NAME --dim D --evals N --algo A [--seed S] "
         "[--repeat R] [--threads T] [--bits B] [--mutation P] [--cost-us U] "
         "[--series-points P] [--json OUT]\n"
         "  NAME: sphere|f1 schwefel222|f2 schwefel12|f3 rosenbrock|f5 quartic|f7 rastrigin|f9\n"
         "  A: thesis cmaes sga de pso; T 0 = all cores (thesis GA only; pagmo's run serially)\n"
         "  --bits, --mutation: the thesis GA's bits per parameter (10) and per-bit rate (0.15)\n"
         "  --cost-us: CPU time (us) spent in every evaluation, standing in for a costly "
         "objective\n";
}

BenchOptions parse_bench_options(const std::vector<std::string>& args) {
  const CliArgs a(args, {.valued = {"--function", "--dim", "--evals", "--algo", "--seed",
                                    "--repeat", "--threads", "--bits", "--mutation", "--cost-us",
                                    "--series-points", "--json"}});
  BenchOptions o;
  if (a.help()) {
    o.help = true;
    return o;
  }
  // Each value checked in the order of the usage, so the first bad one is the one named.
  std::string v = a.required("--function");
  const auto id = parse_test_function(v);
  if (!id) throw ConfigError(kWhere, "--function", "unknown function '" + v + "'");
  o.function = *id;
  a.required("--dim");
  o.dim = static_cast<std::size_t>(a.integer("--dim", 0, 1, 10000));
  a.required("--evals");
  o.evals = static_cast<std::uint64_t>(a.integer("--evals", 0, 0, 1'000'000'000));
  v = a.required("--algo");
  o.algo = v;
  if (v != "thesis") {
    o.pagmo = parse_pagmo_algorithm(v);
    if (!o.pagmo) {
      throw ConfigError(kWhere, "--algo", "unknown algorithm '" + v + "' (thesis cmaes sga de pso)");
    }
  }
  o.seed = static_cast<std::uint64_t>(
      a.integer("--seed", static_cast<int64_t>(o.seed), 0, std::numeric_limits<int64_t>::max()));
  o.repeat = static_cast<std::size_t>(a.integer("--repeat", static_cast<int64_t>(o.repeat), 1, 10000));
  o.threads = static_cast<std::size_t>(a.integer("--threads", static_cast<int64_t>(o.threads), 0, 1024));
  o.ga.bits_per_parameter = static_cast<std::size_t>(
      a.integer("--bits", static_cast<int64_t>(o.ga.bits_per_parameter), 1, 52));
  o.ga.mutation_rate = a.real("--mutation", o.ga.mutation_rate, 0.0, 1.0);
  o.cost_us = a.real("--cost-us", o.cost_us, 0.0, 1e7);
  o.series_points = static_cast<std::size_t>(
      a.integer("--series-points", static_cast<int64_t>(o.series_points), 1, 100000));
  o.json_path = a.str("--json", o.json_path);
  if (o.evals < o.ga.population || o.evals > 1000000000ULL) {
    throw ConfigError(kWhere, "--evals",
                      "must be in " + std::to_string(o.ga.population) +
                          "..1e9 (at least one "
                          "population)");
  }
  return o;
}

int run_bench(const BenchOptions& o, const MpiSession& mpi) {
  ThreadEvaluator threads(o.threads);
  std::unique_ptr<MpiEvaluator> mpi_evaluator;
  if (mpi.active()) mpi_evaluator = std::make_unique<MpiEvaluator>(mpi, threads);
  BatchEvaluator& evaluator =
      mpi_evaluator ? static_cast<BatchEvaluator&>(*mpi_evaluator) : threads;

  const std::vector<std::uint64_t> marks = checkpoints(o.evals, o.series_points);
  std::vector<std::vector<double>> at_mark(marks.size());
  std::vector<double> finals;
  nlohmann::json runs = nlohmann::json::array();
  std::uint64_t total_evals = 0;

  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < o.repeat; ++k) {
    const std::uint64_t seed = o.seed + k;
    TestFunction problem(o.function, o.dim, seed, o.cost_us);
    ConvergenceTrace trace(o.evals);
    const OptimiseResult r = o.pagmo ? run_pagmo(*o.pagmo, o.ga.population, seed, problem, trace)
                                     : run_thesis_ga(o.ga, seed, problem, evaluator, trace);
    total_evals += r.evaluations;
    finals.push_back(r.best_f);
    const auto& best = trace.best_so_far();
    for (std::size_t m = 0; m < marks.size(); ++m) {
      const std::uint64_t e = std::min<std::uint64_t>(marks[m], best.size());
      at_mark[m].push_back(best[e - 1]);
    }
    nlohmann::json run = {
        {"seed", seed},
        {"final_best", r.best_f},
        {"evaluations", r.evaluations},
        {"best_x", std::vector<double>(r.best_x.data(), r.best_x.data() + r.best_x.size())}};
    if (!o.pagmo) run["generations"] = r.generations;
    runs.push_back(std::move(run));
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (mpi.rank() != 0) return kExitOk;

  nlohmann::json series = {{"evaluations", marks}};
  std::vector<double> mean, sd;
  for (const auto& values : at_mark) {
    mean.push_back(mean_of(values));
    sd.push_back(std_of(values));
  }
  series["mean"] = mean;
  series["std"] = sd;
  std::vector<double> sorted = finals;
  std::sort(sorted.begin(), sorted.end());

  nlohmann::json out = {{"command", "bench"},
                        {"function", std::string(test_function_name(o.function))},
                        {"dim", o.dim},
                        {"evals", o.evals},
                        {"algo", o.algo},
                        {"seed", o.seed},
                        {"repeat", o.repeat},
                        {"population", o.ga.population},
                        {"cost_us", o.cost_us},
                        {"runs", runs},
                        {"series", series},
                        {"final_best",
                         {{"mean", mean_of(finals)},
                          {"std", std_of(finals)},
                          {"min", sorted.front()},
                          {"max", sorted.back()},
                          {"median", sorted[sorted.size() / 2]}}},
                        // Everything that may differ between equal runs lives here, and only here.
                        {"parallel",
                         {{"ranks", mpi.size()},
                          {"threads", o.pagmo ? std::size_t{1} : threads.workers()},
                          {"wall_s", wall_s},
                          {"evals_per_s", static_cast<double>(total_evals) / wall_s}}}};
  if (o.pagmo) {
    out["settings"] = pagmo_algorithm_settings(*o.pagmo);
  } else {
    out["settings"] = {{"bits_per_parameter", o.ga.bits_per_parameter},
                       {"mutation_rate_per_bit", o.ga.mutation_rate},
                       {"best_kept", o.ga.best_kept},
                       {"worst_kept", o.ga.worst_kept}};
  }
  if (!o.json_path.empty()) {
    std::ofstream file(o.json_path);
    if (!file) throw ConfigError(o.json_path, "--json", "cannot open for writing");
    file << out.dump(1) << '\n';
    if (!file) throw std::runtime_error(o.json_path + ": write failed");
  }
  std::cout << test_function_name(o.function) << " D=" << o.dim << " evals=" << o.evals << " "
            << o.algo << " repeat=" << o.repeat << ": final best mean " << mean_of(finals)
            << " std " << std_of(finals) << ", " << static_cast<double>(total_evals) / wall_s
            << " evals/s (" << mpi.size() << " rank(s), " << out["parallel"]["threads"]
            << " thread(s))\n";
  return kExitOk;
}

}  // namespace poise::ga
