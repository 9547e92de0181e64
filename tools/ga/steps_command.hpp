#pragma once
// `poise-ga steps`: the step table's answers (policy/balance/step_table.hpp) optimised in the
// simulated robot (SimStepProblem, CMA-ES), written in the policy's format by its own writer and
// read back through its own loader (docs/ga.md, "poise-ga steps").

#include <cstdint>
#include <string>
#include <vector>

#include "rt/cli_args.hpp"

namespace poise::ga {

struct StepsOptions {
  bool help = false;
  std::string config_path;
  std::string out_path;
  std::uint64_t evals = 0;  // 0: the config's
  std::uint64_t seed = 0;   // 0: the config's
  std::size_t threads = 1;
  std::vector<std::string> only;  // directions to optimise (front, behind); empty: all
  // Score a written table instead of optimising: each answer over its pushes (and --sizes).
  std::string check_path;
  // Start each answer from this table's answer for the same direction (the one whose band
  // holds the cell's band's lower end, else its first) instead of the config's `start` lunge.
  std::string start_path;
};

std::string steps_usage();
StepsOptions parse_steps_options(const std::vector<std::string>& args);
int run_steps(const StepsOptions& o);

}  // namespace poise::ga
