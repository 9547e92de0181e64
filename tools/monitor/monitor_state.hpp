#pragma once
// What poise-monitor has seen so far: the latest sample of each topic, the recent events,
// the controller's status (both decoded by the subscriber library), and running timing
// figures for the live view.

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "ipc/telemetry/received_status.hpp"
#include "ipc/telemetry/telemetry_event.hpp"
#include "poise_telemetry.h"

namespace poise {

struct MonitorState {
  static constexpr std::size_t kRecentEvents = 8;

  bool have_currents = false, have_commands = false, have_imu = false, have_estimates = false,
       have_state = false, have_timing = false;
  poise_telemetry_Currents currents{};
  poise_telemetry_Commands commands{};
  poise_telemetry_Imu imu{};
  poise_telemetry_Estimates estimates{};
  poise_telemetry_State state{};
  poise_telemetry_Timing timing{};
  std::deque<TelemetryEvent> events;  // newest last
  uint64_t events_seen = 0;
  std::optional<ReceivedStatus> status;  // the latest, once one has arrived
  // The loop time of the latest per-cycle sample received, any topic (live labels' stamp).
  std::optional<int64_t> latest_t_ns;
  // The live labeller's last answer ("label 3: R1 from front ..."), kept on the redrawn view.
  std::string label_reply;

  // Timing over everything received since start.
  int64_t max_wake_latency_ns = 0;
  int64_t max_compute_ns = 0;
  double sum_wake_latency_ns = 0.0;
  uint64_t timing_samples = 0;

  void on_sample_time(int64_t t_ns) {
    if (!latest_t_ns || t_ns > *latest_t_ns) latest_t_ns = t_ns;
  }

  void on_timing(const poise_telemetry_Timing& t) {
    timing = t;
    have_timing = true;
    max_wake_latency_ns = std::max(max_wake_latency_ns, t.wake_latency_ns);
    max_compute_ns = std::max(max_compute_ns, t.compute_ns);
    sum_wake_latency_ns += static_cast<double>(t.wake_latency_ns);
    ++timing_samples;
  }

  void on_event(const TelemetryEvent& e) {
    events.push_back(e);
    while (events.size() > kRecentEvents) events.pop_front();
    ++events_seen;
  }

  void on_status(const ReceivedStatus& s) { status = s; }
};

}  // namespace poise
