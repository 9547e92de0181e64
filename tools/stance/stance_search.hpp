#pragma once
// Standing cheaply (docs/method.md §9): in the simulator, the stable stance that draws the least
// total current. A stance is four numbers with both feet flat and the legs mirror images:
//   knee_rad        knee bend (both knees)
//   ankle_rad       ankle pitch beyond the flat-foot value -knee/2 (tilts the whole body)
//   hip_rad         hip pitch beyond -knee/2 (the trunk's lean over the legs)
//   width_rad       hip roll outwards (left +, right -), ankle roll back to flat
// Each candidate is placed on the floor in a fresh simulated robot, left to settle, then the
// sensed supply currents (the 11 channels the robot itself measures, counts -> amps) are
// averaged. Stable: not fallen, base tilt and gyro below the limits while measuring, and (for
// the finalists) still standing after every check push. Search: a grid, then coordinate
// descent with halving steps around the best stable point. Not RT; a command-line tool.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "drivers/sim/sim_config.hpp"

namespace poise::stance {

inline constexpr int kParams = 4;
using StanceParams = std::array<double, kParams>;  // knee, ankle, hip, width
const char* param_name(int k);

struct StanceSearchConfig {
  std::string file;
  std::string sim_yaml;
  double settle_s = 1.5;   // the simulator's own settling in the candidate stance
  double measure_s = 1.0;  // current averaged over this, after wait_s more
  double wait_s = 0.5;
  double max_tilt_deg = 6.0;     // stable: base tilt below this while measuring ...
  double max_rate_radps = 0.15;  // ... and the gyro's magnitude too
  std::vector<std::string> check_pushes{"R1:soft@0.3", "R1:soft@0.3,from=back"};
  double check_s = 2.5;  // length of each push check run
  int finalists = 5;     // the cheapest stable candidates checked with pushes
  StanceParams lo{0.0, -0.15, -0.3, 0.0};
  StanceParams hi{1.2, 0.15, 0.3, 0.12};
  std::array<int, kParams> grid{7, 5, 5, 3};
  int refine_rounds = 5;
};

// Throws ConfigError (file, field, reason).
StanceSearchConfig load_stance_search_config(const std::string& path);

struct StanceEval {
  StanceParams p{};
  std::vector<double> q_rad;  // the joint angles (description order)
  bool within_limits = false;
  bool stable = false;
  bool pushes_ok = false;  // every check push survived (evaluated for finalists only)
  bool pushes_checked = false;
  double sensed_A = 0;  // mean sum of the sensed channels. Unit: [A]
  double total_A = 0;   // mean sum over every servo (the simulator's truth). Unit: [A]
  double max_tilt_deg = 0;
  double max_rate_radps = 0;
};

class StanceSearch {
 public:
  explicit StanceSearch(const StanceSearchConfig& cfg);
  // The joint angles of a stance (the robot YAML's standing pose with the leg joints replaced).
  std::vector<double> stance_q(const StanceParams& p) const;
  // The robot YAML's standing pose, in the same parameters (exact for TigerBot's pose).
  StanceParams default_params() const;
  StanceEval evaluate(const StanceParams& p);
  // Evaluates the stance against the check pushes; fills pushes_ok.
  void check_pushes(StanceEval& e);
  // Runs the whole search; returns every evaluation (the default stance first).
  std::vector<StanceEval> run(StanceEval& best, StanceEval& standard);
  int evaluations() const { return evaluations_; }

 private:
  StanceSearchConfig cfg_;
  sim::SimConfig sim_;
  int evaluations_ = 0;
  std::map<StanceParams, StanceEval> cache_;  // deterministic: a stance is simulated once
};

}  // namespace poise::stance
