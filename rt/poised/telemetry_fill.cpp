#include "rt/poised/telemetry_fill.hpp"

#include "policy/balance/policy_names.hpp"

#include <algorithm>

namespace poise {

void TelemetryFill::record(const rt::CycleRecord& rec, const rt::CycleInfo& c,
                           const rt::LoopStats& stats, uint32_t safe_reasons,
                           TelemetryRecord& out) {
  out.cycle = rec.cycle;
  out.t_ns = rec.t_ns;
  out.current_seq = rec.in.current.seq;
  out.current_flags = rec.in.current.flags;
  out.n_channels = rec.in.current.n_channels;
  out.counts = rec.in.current.counts;
  out.i_A = rec.est.current_A;
  out.n_joints = rec.cmd.n_joints;
  out.q_cmd_rad = rec.cmd.q_rad;
  out.imu_flags = rec.in.imu.flags;
  out.gyro_radps = rec.in.imu.gyro_radps;
  out.accel_mps2 = rec.in.imu.accel_mps2;
  // The estimator says what is wrong (bits set = problems); telemetry says what is valid.
  const uint32_t f = rec.est.flags;
  const bool usable = (f & (kEstimateUnsafe | kEstBaselineLearning)) == 0;
  uint32_t bits = 0;
  if (usable) bits |= kEstimateTorqueValid | kEstimateSagittalValid | kEstimateCoronalValid;
  if ((f & (kEstImuMissing | kEstImuStale | kEstImuCorrupt)) == 0) {
    bits |= kEstimateOrientationValid;
  }
  if (f & kEstSaturated) bits |= kEstimateSaturated;
  if ((f & kEstBaselineLearning) == 0) bits |= kEstimateBaselineReady;
  out.estimate_flags = bits;
  out.estimator_flags = f;
  out.joint_valid_mask = usable ? ((1u << rec.est.n_joints) - 1u) : 0u;
  out.saturated_mask = rec.est.saturated_mask;
  out.tau_ext_Nm = rec.est.tau_ext_Nm;
  out.sagittal_Nm = rec.est.sagittal_Nm;
  out.sagittal_rate_Nmps = rec.est.sagittal_rate_Nmps;
  out.coronal_Nm = rec.est.coronal_Nm;
  out.coronal_rate_Nmps = rec.est.coronal_rate_Nmps;
  out.sagittal_counts = rec.est.sagittal_counts;
  out.coronal_counts = rec.est.coronal_counts;
  out.sagittal_counts_dif = rec.est.sagittal_counts_dif;
  out.coronal_counts_dif = rec.est.coronal_counts_dif;
  out.tilt_pitch_rad = rec.est.tilt_pitch_rad;
  out.tilt_roll_rad = rec.est.tilt_roll_rad;
  out.pitch_rate_radps = rec.est.pitch_rate_radps;
  out.roll_rate_radps = rec.est.roll_rate_radps;
  out.accel_fwd_mps2 = rec.est.accel_fwd_mps2;
  out.accel_left_mps2 = rec.est.accel_left_mps2;
  out.load_share_left = rec.est.load_share_left;
  out.push_Nm = rec.est.push_Nm;
  out.policy_state = static_cast<int32_t>(rec.pol.state);
  out.policy_reason = rec.pol.transition ? static_cast<int32_t>(rec.pol.reason) : 0;
  out.policy_transition = rec.pol.transition ? 1 : 0;
  out.region = static_cast<int32_t>(rec.est.region);
  out.sagittal_dir = rec.est.sagittal_dir;
  out.coronal_dir = rec.est.coronal_dir;
  out.magnitude = static_cast<uint8_t>(rec.est.magnitude);
  out.push_height = static_cast<uint8_t>(rec.pol.push_height);
  out.push_active = rec.est.push_active ? 1 : 0;
  out.pose_progress = rec.pol.progress;
  out.safe_mode_reasons = safe_reasons;
  out.wake_latency_ns = c.woke_ns - c.deadline_ns;
  out.compute_ns = stats.last_compute_ns;  // this cycle's own is known only after it ends
  out.loop_period_ns = prev_woke_ns_ ? c.woke_ns - prev_woke_ns_ : c.period_ns;
  out.overruns = stats.overruns;
  prev_woke_ns_ = c.woke_ns;
}

int TelemetryFill::events(const rt::CycleRecord& rec, std::array<TelemetryEvent, kMaxEvents>& out) {
  int n = 0;
  auto next = [&]() -> TelemetryEvent& {
    TelemetryEvent& ev = out[static_cast<std::size_t>(n++)];
    ev = TelemetryEvent{};
    ev.cycle = rec.cycle;
    ev.t_ns = rec.t_ns;
    return ev;
  };
  const bool classified = rec.est.region != PushRegion::kNone && prev_region_ == PushRegion::kNone;
  prev_region_ = rec.est.region;
  const uint32_t safe = rec.safe_reasons;
  const uint32_t prev = prev_safe_;
  prev_safe_ = safe;
  if (safe != 0 && prev == 0) {
    TelemetryEvent& ev = next();
    ev.kind = TelemetryEventKind::kSafeModeEntered;
    ev.flags = safe;
    ev.set_text("safe stance");
  }
  if (safe == 0 && prev != 0) {
    TelemetryEvent& ev = next();
    ev.kind = TelemetryEventKind::kSafeModeLeft;
    ev.set_text("following the policy again");
  }
  if (rec.est.push_onset) {
    TelemetryEvent& ev = next();
    ev.kind = TelemetryEventKind::kInfo;
    ev.set_text("push onset");
  }
  if (classified) {
    TelemetryEvent& ev = next();
    ev.kind = TelemetryEventKind::kClassification;
    ev.region = static_cast<int32_t>(rec.est.region);
    ev.sagittal_dir = rec.est.sagittal_dir;
    ev.coronal_dir = rec.est.coronal_dir;
    ev.magnitude = static_cast<uint8_t>(rec.est.magnitude);
    ev.magnitude_Nm = rec.est.push_Nm;
    ev.set_text("push classified");
  }
  if (rec.pol.transition) {
    TelemetryEvent& ev = next();
    ev.kind = TelemetryEventKind::kPolicyTransition;
    ev.from_state = static_cast<int32_t>(rec.pol.prev_state);
    ev.to_state = static_cast<int32_t>(rec.pol.state);
    ev.reason = static_cast<uint8_t>(rec.pol.reason);
    ev.set_text(to_string(rec.pol.reason));  // the reason by name
  }
  return n;
}

}  // namespace poise
