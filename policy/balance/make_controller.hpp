#pragma once
// Picks a controller by name: poise (the damped law and the capture step, the default), thesis
// (the Mult law), passive (hold the stance), ankle and hip (IMU PD), imu_step (the ankle PD and
// the capture step decided from the IMU alone). Not RT; the returned stage's step() is.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/policy_stage.hpp"
#include "estimators/model/robot_model.hpp"
#include "policy/balance/pose_table.hpp"
#include "policy/balance/step_table.hpp"

namespace poise::policy {

const std::vector<std::string>& controller_names();

// Throws ConfigError(config file, "controller", ...) for an unknown name. robot: the model the
// capture step plans with; without it poise does not step, and imu_step is refused. steps: the
// step table poise plays its answers from (with step.enabled), nullptr: none.
std::unique_ptr<PolicyStage> make_controller(const std::string& name, const PolicyJoints& pj,
                                             const PoseTable& table, const PolicyConfig& cfg,
                                             const model::RobotModel* robot = nullptr,
                                             const StepTable* steps = nullptr);

// Everything a program needs, loaded from one controller settings file.
struct PolicySetup {
  PolicyConfig cfg;
  PolicyJoints joints;
  PoseTable table;
  std::optional<model::RobotModel> robot;  // the robot YAML's model (the capture step's)
  std::optional<StepTable> steps;          // cfg.step_table_yaml's, when given
  const StepTable* step_table() const { return steps ? &*steps : nullptr; }
};
PolicySetup load_policy_setup(const std::string& config_path);

}  // namespace poise::policy
