#pragma once
// A driver's link counters (RobotIo::link_counters) in poised's report and in the telemetry
// status. Off the RT thread.

#include <string>
#include <vector>

#include "drivers/io/link_counter.hpp"
#include "ipc/telemetry/telemetry_status.hpp"
#include "nlohmann/json.hpp"

namespace poise {

// {"current_board": {"frames": 1200, "crc_errors": 3, ...}, "ssc32": {...}, ...}
nlohmann::json link_report(const std::vector<LinkCounter>& counters);

// Puts the counters ("device.name" and value) and the health state into the status.
void set_link_status(TelemetryStatus& ts, const std::vector<LinkCounter>& counters,
                     const std::string& health);

}  // namespace poise
