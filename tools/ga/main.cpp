// poise-ga: the pose optimiser. `poise-ga bench ...` runs the optimisers on the standard test
// functions; `poise-ga poses ...` optimises the pose table in the simulator, `poise-ga steps ...`
// the step table. Under mpirun every
// rank runs this main; evaluations are spread over the ranks.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/ga/bench_command.hpp"
#include "tools/ga/mpi_evaluator.hpp"
#include "tools/ga/plot_command.hpp"
#if POISE_GA_WITH_POSES
#include "tools/ga/poses_command.hpp"
#include "tools/ga/render_command.hpp"
#include "tools/ga/steps_command.hpp"
#endif

namespace {

std::string usage() {
#if POISE_GA_WITH_POSES
  return poise::ga::bench_usage() + poise::ga::poses_usage() + poise::ga::render_usage() +
         poise::ga::steps_usage() + poise::ga::plot_usage();
#else
  return poise::ga::bench_usage() + poise::ga::plot_usage() +
         "(poses, render, steps: built only with the simulator, POISE_WITH_SIM)\n";
#endif
}

// The ranks' session, opened by main before anything else (MPI_Init takes argc and argv).
poise::ga::MpiSession* g_mpi = nullptr;

int run(int argc, char** argv) {
  poise::ga::MpiSession& mpi = *g_mpi;
  const bool root = mpi.rank() == 0;
  if (argc < 2) {
    throw poise::ConfigError("command line", "subcommand", "missing (bench, poses, render, steps, plot)");
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  // Each subcommand's flags are read by the one command-line reader (rt/cli_args);
  // `poise-ga --help` and `poise-ga SUBCOMMAND --help` print the usage.
  const auto help = [&] {
    if (root) std::cout << usage();
    return poise::kExitOk;
  };
  if (command == "--help" || command == "-h") return help();
  if (command == "bench") {
    const auto o = poise::ga::parse_bench_options(args);
    return o.help ? help() : poise::ga::run_bench(o, mpi);
  }
  if (command == "plot") {
    const auto o = poise::ga::parse_plot_options(args);
    if (o.help) return help();
    return root ? poise::ga::run_plot(o) : poise::kExitOk;
  }
#if POISE_GA_WITH_POSES
  if (command == "poses") {
    const auto o = poise::ga::parse_poses_options(args);
    return o.help ? help() : poise::ga::run_poses(o, mpi);
  }
  if (command == "render") {
    const auto o = poise::ga::parse_render_options(args);
    if (o.help) return help();
    if (!root) return poise::kExitOk;  // one picture set, not one a rank
    return poise::ga::run_render(o);
  }
  if (command == "steps") {
    const auto o = poise::ga::parse_steps_options(args);
    if (o.help) return help();
    if (!root) return poise::kExitOk;  // one process: the pushes spread over --threads
    return poise::ga::run_steps(o);
  }
#else
  if (command == "poses" || command == "render" || command == "steps") {
    throw poise::ConfigError("command line", command,
                             "not in this build: it needs the simulator (POISE_WITH_SIM)");
  }
#endif
  throw poise::ConfigError("command line", "subcommand",
                           "unknown '" + command + "' (bench, poses, render, steps, plot)");
}

}  // namespace

int main(int argc, char** argv) {
  poise::ga::MpiSession mpi(&argc, &argv);
  g_mpi = &mpi;
  // Every rank fails alike; rank 0 says why.
  return poise::run_program("poise-ga", run, argc, argv, mpi.rank() == 0);
}
