#pragma once
// The controller's configuration and status as telemetry reports it on poise/status:
// whether it got real-time privileges, its rate, and the names that label the per-cycle
// arrays. Set from start-up code (not the RT thread) with TelemetryPublisher::set_status.

#include <cstdint>
#include <string>
#include <vector>

namespace poise {

struct TelemetryStatus {
  bool realtime = false;  // false: running on the normal scheduler
  std::string sched_policy = "SCHED_OTHER";
  int priority = 0;
  int cpu = -1;  // pinned CPU, -1 = not pinned
  bool mlocked = false;
  double rate_hz = 0.0;
  std::string message;                          // e.g. "running without real-time privileges"
  std::vector<std::string> joint_names;         // description's joint order
  std::vector<std::string> channel_names;       // current-sense channel order
  std::vector<std::string> policy_state_names;  // indexed by State.policy_state
  // The hardware driver's link (drivers/hw/link_health.hpp), refreshed every 0.5 s while the
  // loop runs; empty for drivers without a wire (simulator, replay).
  std::string link_health;                      // e.g. "current_board up rejecting; imu fresh"
  std::vector<std::string> link_counter_names;  // "device.counter", e.g. current_board.crc_errors
  std::vector<uint64_t> link_counter_values;    // same order
};

}  // namespace poise
