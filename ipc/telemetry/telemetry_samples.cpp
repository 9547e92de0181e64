#include "ipc/telemetry/telemetry_samples.hpp"

#include "estimators/push/tilt_orientation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace poise {
namespace {

template <typename T, std::size_t N, typename U>
void copy_array(const std::array<T, N>& from, U (&to)[N]) {
  for (std::size_t i = 0; i < N; ++i) to[i] = static_cast<U>(from[i]);
}

}  // namespace

static_assert(sizeof(poise_telemetry_Currents::counts) / sizeof(uint16_t) == kMaxCurrentChannels);
static_assert(sizeof(poise_telemetry_Commands::q_cmd_rad) / sizeof(double) == kMaxJoints);
static_assert(TelemetryEvent::kTextSize == sizeof(poise_telemetry_Event::text));

void tilt_quaternion(const TelemetryRecord& r, std::array<double, 4>& q) {
  q = tilt_quaternion_wxyz(r.tilt_pitch_rad, r.tilt_roll_rad);
}

void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_Currents& s) {
  s.cycle = r.cycle;
  s.seq = seq;
  s.t_ns = r.t_ns;
  s.board_seq = r.current_seq;
  s.flags = r.current_flags;
  s.n_channels = r.n_channels;
  copy_array(r.counts, s.counts);
  copy_array(r.i_A, s.i_A);
}

void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_Commands& s) {
  s.cycle = r.cycle;
  s.seq = seq;
  s.t_ns = r.t_ns;
  s.n_joints = r.n_joints;
  copy_array(r.q_cmd_rad, s.q_cmd_rad);
}

void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_Imu& s) {
  s.cycle = r.cycle;
  s.seq = seq;
  s.t_ns = r.t_ns;
  s.flags = r.imu_flags;
  copy_array(r.gyro_radps, s.gyro_radps);
  copy_array(r.accel_mps2, s.accel_mps2);
  std::array<double, 4> q{};
  tilt_quaternion(r, q);
  copy_array(q, s.q_WB_wxyz);
}

void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_Estimates& s) {
  s.cycle = r.cycle;
  s.seq = seq;
  s.t_ns = r.t_ns;
  s.n_joints = r.n_joints;
  s.joint_valid_mask = r.joint_valid_mask;
  s.flags = r.estimate_flags;
  s.estimator_flags = r.estimator_flags;
  s.saturated_mask = r.saturated_mask;
  copy_array(r.tau_ext_Nm, s.tau_ext_Nm);
  s.sagittal_Nm = r.sagittal_Nm;
  s.sagittal_rate_Nmps = r.sagittal_rate_Nmps;
  s.coronal_Nm = r.coronal_Nm;
  s.coronal_rate_Nmps = r.coronal_rate_Nmps;
  s.sagittal_counts = r.sagittal_counts;
  s.coronal_counts = r.coronal_counts;
  s.sagittal_counts_dif = r.sagittal_counts_dif;
  s.coronal_counts_dif = r.coronal_counts_dif;
  s.tilt_pitch_rad = r.tilt_pitch_rad;
  s.tilt_roll_rad = r.tilt_roll_rad;
  s.pitch_rate_radps = r.pitch_rate_radps;
  s.roll_rate_radps = r.roll_rate_radps;
  s.accel_fwd_mps2 = r.accel_fwd_mps2;
  s.accel_left_mps2 = r.accel_left_mps2;
  s.load_share_left = r.load_share_left;
  s.push_Nm = r.push_Nm;
}

void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_State& s) {
  s.cycle = r.cycle;
  s.seq = seq;
  s.t_ns = r.t_ns;
  s.policy_state = r.policy_state;
  s.policy_reason = r.policy_reason;
  s.policy_transition = r.policy_transition != 0;
  s.region = r.region;
  s.sagittal_dir = r.sagittal_dir;
  s.coronal_dir = r.coronal_dir;
  s.magnitude = r.magnitude;
  s.push_height = r.push_height;
  s.push_active = r.push_active != 0;
  s.pose_progress = r.pose_progress;
  s.safe_mode_reasons = r.safe_mode_reasons;
}

void fill_sample(const TelemetryRecord& r, uint32_t seq, uint64_t ring_drops, uint64_t event_drops,
                 poise_telemetry_Timing& s) {
  s.cycle = r.cycle;
  s.seq = seq;
  s.t_ns = r.t_ns;
  s.wake_latency_ns = r.wake_latency_ns;
  s.compute_ns = r.compute_ns;
  s.loop_period_ns = r.loop_period_ns;
  s.overruns = r.overruns;
  s.ring_drops = ring_drops;
  s.event_drops = event_drops;
}

void fill_sample(const TelemetryEvent& e, uint32_t seq, poise_telemetry_Event& s) {
  s.cycle = e.cycle;
  s.seq = seq;
  s.t_ns = e.t_ns;
  s.kind = static_cast<uint8_t>(e.kind);
  s.region = e.region;
  s.sagittal_dir = e.sagittal_dir;
  s.coronal_dir = e.coronal_dir;
  s.magnitude = e.magnitude;
  s.reason = e.reason;
  s.magnitude_Nm = e.magnitude_Nm;
  s.from_state = e.from_state;
  s.to_state = e.to_state;
  s.flags = e.flags;
  // The RT side may have left the text unterminated only if it bypassed set_text; never
  // publish past the buffer.
  std::memcpy(s.text, e.text, sizeof(s.text));
  s.text[sizeof(s.text) - 1] = '\0';
}

void read_sample(const poise_telemetry_Event& s, TelemetryEvent& e) {
  e.cycle = s.cycle;
  e.t_ns = s.t_ns;
  e.kind = static_cast<TelemetryEventKind>(s.kind);
  e.region = s.region;
  e.sagittal_dir = static_cast<int8_t>(s.sagittal_dir);
  e.coronal_dir = static_cast<int8_t>(s.coronal_dir);
  e.magnitude = s.magnitude;
  e.reason = s.reason;
  e.magnitude_Nm = s.magnitude_Nm;
  e.from_state = s.from_state;
  e.to_state = s.to_state;
  e.flags = s.flags;
  e.set_text(s.text);
}

namespace {

std::vector<std::string> strings(const dds_sequence_string& q) {
  std::vector<std::string> v;
  for (uint32_t i = 0; i < q._length; ++i) v.emplace_back(q._buffer[i] ? q._buffer[i] : "");
  return v;
}

}  // namespace

void read_sample(const poise_telemetry_Status& s, ReceivedStatus& out) {
  out.realtime = s.realtime;
  out.sched_policy = s.sched_policy ? s.sched_policy : "";
  out.priority = s.priority;
  out.cpu = s.cpu;
  out.mlocked = s.mlocked;
  out.rate_hz = s.rate_hz;
  out.message = s.message ? s.message : "";
  out.joint_names = strings(s.joint_names);
  out.joint_labels = strings(s.joint_labels);
  out.channel_names = strings(s.channel_names);
  out.policy_state_names = strings(s.policy_state_names);
  out.transition_reason_names = strings(s.transition_reason_names);
  out.region_names = strings(s.region_names);
  out.magnitude_names = strings(s.magnitude_names);
  out.push_height_names = strings(s.push_height_names);
  out.safe_reason_names = strings(s.safe_reason_names);
  out.link_health = s.link_health ? s.link_health : "";
  out.link_counter_names = strings(s.link_counter_names);
  out.link_counter_values.assign(s.link_counter_values._buffer,
                                 s.link_counter_values._buffer + s.link_counter_values._length);
  out.t_ns = s.t_ns;
  out.status_seq = s.status_seq;
  out.records_popped = s.records_popped;
  out.ring_drops = s.ring_drops;
  out.event_drops = s.event_drops;
  out.samples_published = s.samples_published;
  static_assert(sizeof(s.topic_published) / sizeof(s.topic_published[0]) == kTopicCount);
  for (std::size_t i = 0; i < kTopicCount; ++i) out.topic_published[i] = s.topic_published[i];
  out.final_status = s.final_status;
}

}  // namespace poise
