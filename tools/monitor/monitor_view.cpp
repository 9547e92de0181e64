#include "tools/monitor/monitor_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "ipc/telemetry/telemetry_event.hpp"
#include "ipc/telemetry/telemetry_names.hpp"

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

std::string bit_names(uint64_t bits, const std::vector<std::string>& names) {
  std::string out;
  for (unsigned bit = 0; bit < 64; ++bit) {
    if (((bits >> bit) & 1u) == 0) continue;
    if (!out.empty()) out += ", ";
    out += bit < names.size() && !names[bit].empty() ? names[bit] : "bit" + std::to_string(bit);
  }
  return out.empty() ? "none" : out;
}

std::string describe_event(const TelemetryEvent& e,
                           const std::vector<std::string>& safe_reason_names) {
  namespace tn = telemetry_names;
  std::string out;
  appendf(out, "cycle %-8llu %-18s", static_cast<unsigned long long>(e.cycle), to_string(e.kind));
  switch (e.kind) {
    case TelemetryEventKind::kClassification:
      appendf(out, " %s %s %s %.2f N m", tn::region(e.region),
              tn::direction(e.sagittal_dir, e.coronal_dir), tn::magnitude(e.magnitude),
              e.magnitude_Nm);
      break;
    case TelemetryEventKind::kPolicyTransition:
      appendf(out, " %s -> %s (%s)", tn::policy_state(e.from_state), tn::policy_state(e.to_state),
              tn::reason(e.reason));
      break;
    case TelemetryEventKind::kSafeModeEntered:
      appendf(out, " (%s)", bit_names(e.flags, safe_reason_names).c_str());
      break;
    case TelemetryEventKind::kFault:
      appendf(out, " flags 0x%x", e.flags);
      break;
    default:
      break;
  }
  appendf(out, "  %s", e.text);
  return out;
}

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
    namespace tn = telemetry_names;
    const auto& t = s.state;
    const std::string safe =
        t.safe_mode_reasons == 0 ? "off"
                                 : "ON (" + bit_names(t.safe_mode_reasons, st.safe_reason_names) + ")";
    appendf(out, "state  %s  pose %.2f  push %s%s %s %s  height %s  safe mode %s\n",
            tn::policy_state(t.policy_state), t.pose_progress, t.push_active ? "active " : "",
            tn::region(t.region), tn::direction(t.sagittal_dir, t.coronal_dir),
            tn::magnitude(t.magnitude), tn::push_height(t.push_height),
            safe.c_str());
  }
  if (!st.link_health.empty()) {
    // The link's state in words, then every counter that has moved: a clean link shows its
    // frame and move counts, a bad one its rejects beside them.
    appendf(out, "link   %s\n", st.link_health.c_str());
    std::string line = "      ";
    const std::size_t n = std::min(st.link_counter_names.size(), st.link_counter_values.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (st.link_counter_values[i] == 0) continue;
      std::string item = " " + st.link_counter_names[i] + " " +
                         std::to_string(st.link_counter_values[i]);
      if (line.size() + item.size() > 100) {
        out += line + "\n";
        line = "      ";
      }
      line += item;
    }
    if (line.size() > 6) out += line + "\n";
  }
  if (s.have_estimates) {
    const auto& e = s.estimates;
    appendf(out,
            "push   sagittal %.3f N m (%+.2f N m/s, %.0f counts)  coronal %.3f N m (%+.2f N m/s,"
            " %.0f counts)  about the feet %.2f N m  flags 0x%x\n",
            e.sagittal_Nm, e.sagittal_rate_Nmps, e.sagittal_counts, e.coronal_Nm,
            e.coronal_rate_Nmps, e.coronal_counts, e.push_Nm, e.estimator_flags);
    appendf(out,
            "body   tilt pitch %+.2f deg roll %+.2f deg  rate %+.3f / %+.3f rad/s  accel fwd %+.2f"
            " left %+.2f m/s^2  load left %.0f %%\n",
            e.tilt_pitch_rad * 180.0 / M_PI, e.tilt_roll_rad * 180.0 / M_PI, e.pitch_rate_radps,
            e.roll_rate_radps, e.accel_fwd_mps2, e.accel_left_mps2, 100.0 * e.load_share_left);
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
      const auto& labels = st.joint_labels.empty() ? st.joint_names : st.joint_labels;
      appendf(out, "  %-12s", name_or_index(labels, j, "joint").c_str());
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
  if (!s.label_reply.empty()) out += "labels " + s.label_reply + "\n";
  if (!s.events.empty()) {
    appendf(out, "events (%llu seen)\n", static_cast<unsigned long long>(s.events_seen));
    for (const TelemetryEvent& e : s.events) {
      out += "  " + describe_event(e, st.safe_reason_names) + "\n";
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
