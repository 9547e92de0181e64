#pragma once
// `poise-ga bench`: one optimiser on one test function, repeated over seeds, at an exact
// evaluation budget; writes the convergence series and the final bests as JSON.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/ga/mpi_evaluator.hpp"
#include "tools/ga/pagmo_optimiser.hpp"
#include "tools/ga/test_function.hpp"
#include "tools/ga/thesis_ga.hpp"

namespace poise::ga {

struct BenchOptions {
  bool help = false;  // --help: print the usage, nothing else
  TestFunctionId function = TestFunctionId::kSphere;
  std::size_t dim = 0;
  std::uint64_t evals = 0;
  std::string algo;                     // "thesis" or a pagmo algorithm's name
  std::optional<PagmoAlgorithm> pagmo;  // set unless algo == "thesis"
  std::uint64_t seed = 1;
  std::size_t repeat = 1;
  std::size_t threads = 1;  // 0: all hardware threads
  double cost_us = 0.0;
  std::size_t series_points = 100;
  ThesisGaConfig ga;
  std::string json_path;  // empty: no file
};

// Parses the arguments after "bench". Throws ConfigError("command line", flag, reason).
BenchOptions parse_bench_options(const std::vector<std::string>& args);
std::string bench_usage();

// Runs the benchmark; rank 0 writes the JSON and a summary line on stdout. Returns an exit code.
int run_bench(const BenchOptions& options, const MpiSession& mpi);

}  // namespace poise::ga
