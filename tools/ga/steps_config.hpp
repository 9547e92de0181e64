#pragma once
// The configuration of `poise-ga steps` (tools/ga/steps.yaml is the shipped one): the simulated
// robot, the estimator's gyro axes, the policy's limiter, the optimiser's settings, the decision
// rule written into the table, the score, the joints with their bounds, and the answers to find,
// each a group (chest, side_shoulder, side_knee) and direction, a band of rise times and the
// pushes that stand for it.

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_config.hpp"
#include "estimators/push/estimator_config.hpp"
#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/step_table.hpp"
#include "tools/ga/sim_step_problem.hpp"

namespace poise::ga {

struct StepCell {  // one answer to find
  policy::StepSlot slot;  // a chest direction, or a side group and side
  std::vector<std::string> push_text;
  std::vector<sim::PushSpec> pushes;
  std::vector<double> lunge_start;  // empty: standing
  double rise_min_s = 0, rise_max_s = 1;  // the band in the optimiser's runs
  // The band written into the table (table_rise_s; default rise_s): where the closed loop's rise
  // times differ from the open-loop runs' (poise counters from the push's detection on).
  double table_rise_min_s = 0, table_rise_max_s = 1;
};

struct StepsConfig {
  std::string file;
  sim::SimConfig sim;
  est::EstimatorConfig est;
  policy::PolicyConfig policy;
  policy::PolicyJoints pj;
  std::uint64_t evals = 1000, seed = 1;
  double cmaes_sigma0 = 0.3;
  std::size_t cmaes_population = 12, cmaes_initial_sample = 60;
  StepProblemSettings s;
  std::vector<PoseJoint> joints;
  std::vector<StepCell> cells;
};

// Not RT-safe. Throws ConfigError(file, field, reason).
StepsConfig load_steps_config(const std::string& path);

}  // namespace poise::ga
