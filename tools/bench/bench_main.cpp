// poise-bench: every benchmark of the project in one Google Benchmark binary. Each part of
// the project adds its own bench_*.cpp through target_sources(poise-bench ...).
#include <benchmark/benchmark.h>

#include <cstdio>

#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"

namespace {

void print_usage() {
  std::fputs(
      "usage: poise-bench [--benchmark_filter=REGEX] [--benchmark_repetitions=N]\n"
      "                   [--benchmark_format=console|json|csv] [--benchmark_out=FILE]\n"
      "                   [--benchmark_min_time=S] [other --benchmark_* flags]\n"
      "\n"
      "Every benchmark of poise (rings, estimator, policy, model, simulator, telemetry, GA) in\n"
      "one Google Benchmark binary; its --benchmark_* flags take the form --flag=value.\n"
      "Exit codes: 0 ok, 2 bad command line.\n",
      stdout);
}

// What Google Benchmark left of the command line must be nothing; then every benchmark.
int run(int argc, char** argv) {
  const poise::CliArgs rest(argc, argv, {});
  if (rest.help()) {
    print_usage();
    return poise::kExitOk;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return poise::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // Google Benchmark takes its own --benchmark_* flags (and prints the usage for --help, exit 0);
  // whatever it leaves is checked by the command-line reader every program uses.
  benchmark::Initialize(&argc, argv, print_usage);
  return poise::run_program("poise-bench", run, argc, argv);
}
