#pragma once
// The live terminal view of poise-monitor as text: per-joint currents and estimates, state,
// loop timing, recent events, losses. The caller decides how to put it on the screen.

#include <optional>
#include <cstdint>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_subscriber.hpp"
#include "tools/monitor/monitor_state.hpp"

namespace poise {

// One event in words: kind, and for a classification region, direction, class and size; for
// a policy transition the states and the reason; for safe mode the reasons, named from the
// status's table (safe_reason_names; "bitN" for a bit it does not name, or before a status
// has arrived). The live view and the plain log use it.
std::string describe_event(const TelemetryEvent& e,
                           const std::vector<std::string>& safe_reason_names = {});

// The bits set in `bits`, by the names of `names` (bit 0 first), comma-separated; "none"
// when no bit is set.
std::string bit_names(uint64_t bits, const std::vector<std::string>& names);

std::string render_monitor_view(const MonitorState& state, const TelemetrySubscriber& sub,
                                double elapsed_s);

// One line per subscribed topic: received, gaps, loss %; and, once the publisher's final
// status has arrived, what it published and the fraction of that received (which also
// counts losses before the first and after the last sample seen, invisible to gaps).
std::string render_monitor_summary(const TelemetrySubscriber& sub,
                                   const std::optional<ReceivedStatus>& status,
                                   double elapsed_s);

}  // namespace poise
