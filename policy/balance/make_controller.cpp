#include "policy/balance/make_controller.hpp"

#include "policy/balance/imu_pd_controller.hpp"
#include "policy/balance/pose_controller.hpp"
#include "rt/config_error.hpp"

namespace poise::policy {

const std::vector<std::string>& controller_names() {
  static const std::vector<std::string> names = {"poise", "thesis", "passive", "ankle", "hip",
                                                  "imu_step"};
  return names;
}

std::unique_ptr<PolicyStage> make_controller(const std::string& name, const PolicyJoints& pj,
                                             const PoseTable& table, const PolicyConfig& cfg,
                                             const model::RobotModel* robot,
                                             const StepTable* steps) {
  if (name == "poise")
    return std::make_unique<PoseController>(pj, table, cfg, false, robot, steps);
  if (name == "thesis") return std::make_unique<PoseController>(pj, table, cfg, true);
  if (name == "passive") return std::make_unique<PassiveController>(pj, cfg);
  if (name == "ankle") return std::make_unique<ImuPdController>(pj, cfg, PdStrategy::kAnkle);
  if (name == "hip") return std::make_unique<ImuPdController>(pj, cfg, PdStrategy::kHip);
  if (name == "imu_step") {
    if (!robot)
      throw ConfigError(cfg.path.empty() ? "command line" : cfg.path, "controller",
                        "imu_step needs the robot model (the step planner's)");
    return std::make_unique<ImuPdController>(pj, cfg, PdStrategy::kAnkle, robot);
  }
  throw ConfigError(cfg.path.empty() ? "command line" : cfg.path, "controller",
                    "unknown controller '" + name +
                        "' (poise, thesis, passive, ankle, hip, imu_step)");
}

PolicySetup load_policy_setup(const std::string& config_path) {
  PolicySetup s;
  s.cfg = load_policy_config(config_path);
  s.robot = model::load_robot_model(s.cfg.robot_yaml);
  s.joints = policy_joints(*s.robot);
  s.table = load_pose_table(s.cfg.pose_table_yaml, s.joints, &*s.robot);
  if (!s.cfg.step_table_yaml.empty()) s.steps = load_step_table(s.cfg.step_table_yaml, s.joints);
  return s;
}

}  // namespace poise::policy
