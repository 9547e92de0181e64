#pragma once
// What the controller tells telemetry beside the per-cycle records.
//
// TelemetryNames: the labels of the per-cycle arrays, fixed at start-up and given to the
// publisher's constructor, so that no sample (in particular no ROS 2 JointState, whose names
// robot_state_publisher matches against the URDF) is ever published without them.
//
// TelemetryStatus: how the loop runs (RT privileges, rate), known once the RT thread has
// started; set with TelemetryPublisher::set_status.
//
// Both go out on poise/status, together with the names of the estimator's and the policy's
// codes (estimators/push/estimate_names.hpp, policy/balance/policy_names.hpp).

#include <cstdint>
#include <string>
#include <vector>

namespace poise {

struct TelemetryNames {
  std::vector<std::string> joint_names;    // URDF joint names, description's joint order
  std::vector<std::string> joint_labels;   // short labels (LHY, ...), same order
  std::vector<std::string> channel_names;  // current-sense channel order
  // The name of each bit of State.safe_mode_reasons, bit 0 first; the supervisor that sets
  // them sits above ipc/, so its owner hands the table over.
  std::vector<std::string> safe_reason_names;
};

struct TelemetryStatus {
  bool realtime = false;  // false: running on the normal scheduler
  std::string sched_policy = "SCHED_OTHER";
  int priority = 0;
  int cpu = -1;  // pinned CPU, -1 = not pinned
  bool mlocked = false;
  double rate_hz = 0.0;
  std::string message;  // e.g. "running without real-time privileges"
  // The hardware driver's link (drivers/hw/link_health.hpp), refreshed every 0.5 s while the
  // loop runs; empty for drivers without a wire (simulator, replay).
  std::string link_health;                      // e.g. "current_board up rejecting; imu fresh"
  std::vector<std::string> link_counter_names;  // "device.counter", e.g. current_board.crc_errors
  std::vector<uint64_t> link_counter_values;    // same order
};

}  // namespace poise
