#pragma once
// The controllers a campaign can run on its pushes, by name (--controllers). Each is a
// PolicyStage (policy/balance/policy_stage.hpp); "hold" — stand in the standing pose whatever
// happens — is the baseline every push campaign has. The policy helper registers its own here
// (one line in make_controller each), and every listed controller runs on the same pushes.

#include <memory>
#include <string>
#include <vector>

#include "policy/balance/policy_stage.hpp"

namespace poise::campaign {

struct ControllerContext {
  std::string robot_yaml;          // the robot description the sim and estimator use
  std::vector<double> standing_q;  // the standing pose, description order
  std::string policy_yaml;         // the policy's settings (config/policy/poise.yaml)
};

// A --controllers entry: a controller's name, and with the suffix "@imu" that controller driven
// by the IMU-only detector's estimate (estimators/push/imu_only_detector.hpp) instead of the
// current-based estimator's, on the same pushes: what current sensing is worth to it
// (docs/estimation.md, "The value of current sensing").
inline constexpr const char* kImuEstimateSuffix = "@imu";
struct ControllerEntry {
  std::string controller;     // the controller's own name ("poise")
  bool imu_estimate = false;  // driven by the IMU-only estimate
};
// Not RT. Throws ConfigError("command line", "--controllers", ...) for an unknown suffix.
ControllerEntry parse_controller_entry(const std::string& entry);

// Not RT. name: a --controllers entry (a suffix is dropped: the controller is the same).
// Throws ConfigError("command line", "--controllers", ...) for an unknown name.
std::unique_ptr<PolicyStage> make_controller(const std::string& name, const ControllerContext& ctx);
std::vector<std::string> controller_names();

// Holds the standing pose: every cycle's target is the standing pose, state kStanding.
class HoldStandingPolicy final : public PolicyStage {
 public:
  explicit HoldStandingPolicy(const std::vector<double>& standing_q);
  void step(const Estimate& est, const SensorFrame& in, int64_t t_ns, PolicyOutput& out) override;

 private:
  PolicyOutput pose_{};
};

}  // namespace poise::campaign
