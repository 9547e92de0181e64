#pragma once
// The live terminal view of poise-monitor as text: per-joint currents and estimates, state,
// loop timing, recent events, losses. The caller decides how to put it on the screen.

#include <optional>
#include <string>

#include "ipc/telemetry/telemetry_subscriber.hpp"
#include "tools/monitor/monitor_state.hpp"

namespace poise {

// One event in words: kind, and for a classification region, direction, class and size; for
// a policy transition the states and the reason. The live view and the plain log use it.
std::string describe_event(const TelemetryEvent& e);

std::string render_monitor_view(const MonitorState& state, const TelemetrySubscriber& sub,
                                double elapsed_s);

// One line per subscribed topic: received, gaps, loss %; and, once the publisher's final
// status has arrived, what it published and the fraction of that received (which also
// counts losses before the first and after the last sample seen, invisible to gaps).
std::string render_monitor_summary(const TelemetrySubscriber& sub,
                                   const std::optional<ReceivedStatus>& status,
                                   double elapsed_s);

}  // namespace poise
