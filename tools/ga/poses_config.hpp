#pragma once
// The configuration of `poise-ga poses` (tools/ga/poses.yaml is the shipped one): which
// simulated robot, which joints with which bounds, the timeline and the score, the policy's pose
// table to start from, and the cells to optimise, each an entry of that table and the push that
// stands for it.

#include <optional>
#include <string>
#include <vector>

#include "drivers/sim/sim_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/pose_table.hpp"
#include "tools/ga/policy_table_entry.hpp"
#include "tools/ga/pose_score.hpp"
#include "tools/ga/sim_pose_problem.hpp"

namespace poise::ga {

struct PoseCell {
  std::string name;  // the entry's, e.g. chest_front_hard
  TableEntry entry;
  std::string push;  // a --push spec, e.g. "R1:8Nm@0.2"
  sim::PushSpec spec;
};

struct PosesConfig {
  std::string file;
  sim::SimConfig sim;          // with settle_s overridden if the file says so
  std::string algo = "cmaes";  // thesis | cmaes | sga | de | pso
  std::uint64_t evals = 300;   // per cell
  std::uint64_t seed = 1;
  double cmaes_sigma0 = 0.3;          // CMA-ES first step, fraction of each joint range
  std::size_t cmaes_population = 50;  // CMA-ES lambda (the other optimisers use 50)
  PoseTimeline timeline;
  PoseScoreConfig score;
  std::vector<PoseJoint> joints;
  std::vector<PoseCell> cells;
  // The policy's view of the robot (the sim's robot YAML) and the table whose entries the cells
  // replace; the others are written as they are.
  std::string base_table_path;
  policy::PolicyJoints policy_joints;
  policy::PoseTable base_table;
};

// Not RT-safe. Throws ConfigError(file, field, reason).
PosesConfig load_poses_config(const std::string& path);

}  // namespace poise::ga
