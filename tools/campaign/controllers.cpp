#include "tools/campaign/controllers.hpp"

#include "policy/balance/make_controller.hpp"
#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::campaign {

HoldStandingPolicy::HoldStandingPolicy(const std::vector<double>& standing_q) {
  pose_.n_joints = static_cast<uint16_t>(standing_q.size());
  for (std::size_t j = 0; j < standing_q.size() && j < pose_.q_target_rad.size(); ++j)
    pose_.q_target_rad[j] = standing_q[j];
}

void HoldStandingPolicy::step(const Estimate& /*est*/, const SensorFrame& /*in*/, int64_t t_ns,
                              PolicyOutput& out) {
  out = pose_;
  out.t_ns = t_ns;
}

std::vector<std::string> controller_names() {
  std::vector<std::string> n = {"hold"};
  for (const std::string& p : policy::controller_names()) n.push_back(p);
  return n;
}

ControllerEntry parse_controller_entry(const std::string& entry) {
  ControllerEntry e;
  const std::size_t at = entry.find('@');
  e.controller = entry.substr(0, at);
  if (at == std::string::npos) return e;
  if (entry.substr(at) != kImuEstimateSuffix)
    throw ConfigError("command line", "--controllers",
                      "'" + entry + "': the one estimate suffix is " + kImuEstimateSuffix +
                          " (the controller driven by the IMU-only estimate)");
  e.imu_estimate = true;
  return e;
}

std::unique_ptr<PolicyStage> make_controller(const std::string& entry,
                                             const ControllerContext& ctx) {
  const std::string name = parse_controller_entry(entry).controller;
  if (name == "hold") return std::make_unique<HoldStandingPolicy>(ctx.standing_q);
  for (const std::string& p : policy::controller_names()) {
    if (name != p) continue;
    // The policy's controllers (policy/balance/make_controller.hpp), with its own settings.
    const policy::PolicySetup s = policy::load_policy_setup(ctx.policy_yaml);
    yaml::require_same_robot(ctx.policy_yaml, "robot", s.cfg.robot_yaml, "the estimator",
                             ctx.robot_yaml);
    return policy::make_controller(name, s.joints, s.table, s.cfg, &*s.robot,
                                   s.step_table());
  }
  std::string known;
  for (const std::string& n : controller_names()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("command line", "--controllers",
                    "unknown controller '" + name + "' (known: " + known + ")");
}

}  // namespace poise::campaign
