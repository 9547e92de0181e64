#include "tools/monitor/monitor_view.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "ipc/telemetry/telemetry_event.hpp"

namespace poise {
namespace {

void appendf(std::string& out, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& out, const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  if (n > 0) out.append(buf, static_cast<std::size_t>(std::min<int>(n, sizeof(buf) - 1)));
}

std::string name_or_index(const std::vector<std::string>& names, std::size_t i, const char* stem) {
  if (i < names.size() && !names[i].empty()) return names[i];
  return stem + std::to_string(i);
}

double us(int64_t ns) { return static_cast<double>(ns) / 1e3; }

}  // namespace

std::string render_monitor_view(const MonitorState& s, const TelemetrySubscriber& sub,
                                double elapsed_s) {
  std::string out;
  appendf(out, "poise-monitor  t=%.1f s", elapsed_s);
  const ReceivedStatus no_status;  // names fall back to indices until a status arrives
  const ReceivedStatus& st = s.status ? *s.status : no_status;
  if (s.status) {
    appendf(out, "  %s prio %d cpu %d%s  %.0f Hz%s", st.sched_policy.c_str(), st.priority, st.cpu,
            st.mlocked ? " mlocked" : "", st.rate_hz, st.realtime ? "" : "  [NOT REAL-TIME]");
    if (!st.message.empty()) appendf(out, "\n  status: %s", st.message.c_str());
    if (st.final_status) out += "\n  publisher has stopped";
  } else {
    out += "  (no status yet)";
  }
  out += "\n";

  if (s.have_timing) {
    const double mean_us = s.timing_samples > 0
                               ? s.sum_wake_latency_ns / static_cast<double>(s.timing_samples) / 1e3
                               : 0.0;
    appendf(out,
            "loop   cycle %llu  wake %.1f us (mean %.1f, max %.1f)  compute %.1f us (max %.1f)"
            "  period %.3f ms  overruns %llu  ring drops %llu  event drops %llu\n",
            static_cast<unsigned long long>(s.timing.cycle), us(s.timing.wake_latency_ns), mean_us,
            us(s.max_wake_latency_ns), us(s.timing.compute_ns), us(s.max_compute_ns),
            us(s.timing.loop_period_ns) / 1e3, static_cast<unsigned long long>(s.timing.overruns),
            static_cast<unsigned long long>(s.timing.ring_drops),
            static_cast<unsigned long long>(s.timing.event_drops));
  }
  if (s.have_state) {
    const auto ps = static_cast<std::size_t>(s.state.policy_state < 0 ? 0 : s.state.policy_state);
    appendf(out, "state  %s (%d)  region %d  direction %d  pose %.2f  safe-mode reasons 0x%x\n",
            name_or_index(st.policy_state_names, ps, "state").c_str(), s.state.policy_state,
            s.state.region, s.state.direction, s.state.pose_progress, s.state.safe_mode_reasons);
  }
  if (s.have_estimates) {
    appendf(out,
            "push   sagittal %.3f N m (%+.2f N m/s)  coronal %.3f N m (%+.2f N m/s)  flags 0x%x\n",
            s.estimates.sagittal_Nm, s.estimates.sagittal_rate_Nmps, s.estimates.coronal_Nm,
            s.estimates.coronal_rate_Nmps, s.estimates.flags);
  }
  if (s.have_imu) {
    appendf(out, "imu    gyro [%+.3f %+.3f %+.3f] rad/s  accel [%+.2f %+.2f %+.2f] m/s^2\n",
            s.imu.gyro_radps[0], s.imu.gyro_radps[1], s.imu.gyro_radps[2], s.imu.accel_mps2[0],
            s.imu.accel_mps2[1], s.imu.accel_mps2[2]);
  }
  if (s.have_currents) {
    out += "currents\n";
    for (std::size_t i = 0; i < s.currents.n_channels && i < 16; ++i) {
      appendf(out, "  %-10s %4u counts %6.3f A%s",
              name_or_index(st.channel_names, i, "ch").c_str(), s.currents.counts[i],
              s.currents.i_A[i], i % 2 == 1 ? "\n" : "   ");
    }
    if (s.currents.n_channels % 2 == 1) out += "\n";
  }
  if (s.have_estimates || s.have_commands) {
    // Two joints a line, so that 23 joints fit a normal terminal.
    out += "joints          q_cmd rad  tau_ext N m     joints          q_cmd rad  tau_ext N m\n";
    const std::size_t n =
        std::min<std::size_t>(s.have_estimates ? s.estimates.n_joints : s.commands.n_joints, 24);
    for (std::size_t j = 0; j < n; ++j) {
      const bool valid = s.have_estimates && ((s.estimates.joint_valid_mask >> j) & 1u) != 0;
      appendf(out, "  %-12s", name_or_index(st.joint_names, j, "joint").c_str());
      if (s.have_commands) {
        appendf(out, " %+9.4f", s.commands.q_cmd_rad[j]);
      } else {
        out += "          ";
      }
      if (valid) {
        appendf(out, "  %10.4f", s.estimates.tau_ext_Nm[j]);
      } else {
        out += "           -";
      }
      out += (j % 2 == 1 || j + 1 == n) ? "\n" : "   ";
    }
  }
  if (!s.events.empty()) {
    appendf(out, "events (%llu seen)\n", static_cast<unsigned long long>(s.events_seen));
    for (const TelemetryEvent& e : s.events) {
      appendf(out, "  cycle %-8llu %-18s region %d dir %d %.2f N m  %d -> %d  %s\n",
              static_cast<unsigned long long>(e.cycle),
              to_string(e.kind), e.region, e.direction, e.magnitude_Nm, e.from_state, e.to_state,
              e.text);
    }
  }
  out += render_monitor_summary(sub, s.status, elapsed_s);
  return out;
}

std::string render_monitor_summary(const TelemetrySubscriber& sub,
                                   const std::optional<ReceivedStatus>& status, double elapsed_s) {
  std::string out;
  const bool stopped = status && status->final_status;
  appendf(out, "%-20s %10s %8s %8s %8s", "topic", "received", "gaps", "loss %", "rate Hz");
  out += stopped ? "  published  received %\n" : "\n";
  for (TopicId id : kAllTopics) {
    if (!sub.subscribed(id)) continue;
    const TopicStats& st = sub.stats(id);
    appendf(out, "%-20s %10llu %8llu %8.3f %8.1f", std::string(topic_short_name(id)).c_str(),
            static_cast<unsigned long long>(st.received), static_cast<unsigned long long>(st.gaps),
            100.0 * st.loss_fraction(),
            elapsed_s > 0 ? static_cast<double>(st.received) / elapsed_s : 0.0);
    const uint64_t published = stopped ? status->topic_published[static_cast<std::size_t>(id)] : 0;
    if (stopped && topic_kind(id) != TopicKind::kStatus && published > 0) {
      appendf(out, " %10llu %10.3f", static_cast<unsigned long long>(published),
              100.0 * static_cast<double>(st.received) / static_cast<double>(published));
    }
    out += "\n";
  }
  return out;
}

}  // namespace poise
