#pragma once
// `poise-ga poses`: the pose table from the simulator. For each cell (a named push) the
// optimiser searches the leg joints' angles that best settle the pushed robot (SimPoseProblem,
// PoseScore), and the table is written as YAML after every finished cell, so an interrupted run
// continues with --resume.
//
// Parallelism, with results equal to one process: the thesis GA spreads each generation over
// threads and MPI ranks (BatchEvaluator); pagmo's optimisers evaluate one candidate at a time,
// so for them the cells are spread instead: over ranks (cell i on rank i mod size) and, within
// a rank, over threads. Each cell has its own seed (the run's seed + the cell's index in the
// config), so which worker runs it does not matter.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/ga/mpi_evaluator.hpp"

namespace poise::ga {

struct PosesOptions {
  bool help = false;  // --help: print the usage, nothing else
  std::string config_path;
  std::string out_path;
  std::string json_path;               // per-cell convergence traces; empty: none
  std::optional<std::string> algo;     // overrides the config's
  std::optional<std::uint64_t> evals;  // per cell, overrides the config's
  std::optional<std::uint64_t> seed;
  std::optional<double> settle_s;                   // overrides the config's
  std::optional<double> cmaes_sigma0;               // overrides the config's
  std::optional<std::size_t> cmaes_population;      // overrides the config's
  std::optional<std::size_t> cmaes_initial_sample;  // overrides the config's
  std::vector<std::string> cells;                   // only these (empty: all)
  std::size_t threads = 0;                          // 0: all cores
  bool resume = false;
  bool progress = true;
};

// Throws ConfigError("command line", flag, reason).
PosesOptions parse_poses_options(const std::vector<std::string>& args);
std::string poses_usage();
int run_poses(const PosesOptions& options, const MpiSession& mpi);

}  // namespace poise::ga
