#include "rt/poised/telemetry_fill.hpp"

#include "policy/balance/balance_state_machine.hpp"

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
  if ((f & (kEstImuMissing | kEstImuStale)) == 0) bits |= kEstimateOrientationValid;
  if (f & kEstSaturated) bits |= kEstimateSaturated;
  if ((f & kEstBaselineLearning) == 0) bits |= kEstimateBaselineReady;
  out.estimate_flags = bits;
  out.joint_valid_mask = usable ? ((1u << rec.est.n_joints) - 1u) : 0u;
  out.tau_ext_Nm = rec.est.tau_ext_Nm;
  out.sagittal_Nm = rec.est.sagittal_Nm;
  out.sagittal_rate_Nmps = rec.est.sagittal_rate_Nmps;
  out.coronal_Nm = rec.est.coronal_Nm;
  out.coronal_rate_Nmps = rec.est.coronal_rate_Nmps;
  out.policy_state = static_cast<int32_t>(rec.pol.state);
  out.region = static_cast<int32_t>(rec.est.region);
  out.direction = rec.est.sagittal_dir * 10 + rec.est.coronal_dir;
  out.pose_progress = rec.pol.progress;
  out.safe_mode_reasons = safe_reasons;
  out.wake_latency_ns = c.woke_ns - c.deadline_ns;
  out.compute_ns = stats.last_compute_ns;  // this cycle's own is known only after it ends
  out.loop_period_ns = prev_woke_ns_ ? c.woke_ns - prev_woke_ns_ : c.period_ns;
  out.overruns = stats.overruns;
  prev_woke_ns_ = c.woke_ns;
}

bool TelemetryFill::event(const rt::CycleRecord& rec, TelemetryEvent& ev) {
  ev = TelemetryEvent{};
  ev.cycle = rec.cycle;
  ev.t_ns = rec.t_ns;
  const bool classified = rec.est.region != PushRegion::kNone && prev_region_ == PushRegion::kNone;
  prev_region_ = rec.est.region;
  const uint32_t safe = rec.safe_reasons;
  const uint32_t prev = prev_safe_;
  prev_safe_ = safe;
  if (safe != 0 && prev == 0) {
    ev.kind = TelemetryEventKind::kSafeModeEntered;
    ev.flags = safe;
    ev.set_text("safe stance");
    return true;
  }
  if (safe == 0 && prev != 0) {
    ev.kind = TelemetryEventKind::kSafeModeLeft;
    ev.set_text("following the policy again");
    return true;
  }
  if (classified) {
    ev.kind = TelemetryEventKind::kClassification;
    ev.region = static_cast<int32_t>(rec.est.region);
    ev.direction = rec.est.sagittal_dir * 10 + rec.est.coronal_dir;
    ev.magnitude_Nm = rec.est.push_Nm;
    ev.flags = static_cast<uint32_t>(rec.est.magnitude);
    ev.set_text("push classified");
    return true;
  }
  if (rec.est.push_onset) {
    ev.kind = TelemetryEventKind::kInfo;
    ev.set_text("push onset");
    return true;
  }
  if (rec.pol.transition) {
    ev.kind = TelemetryEventKind::kPolicyTransition;
    ev.from_state = static_cast<int32_t>(rec.pol.prev_state);
    ev.to_state = static_cast<int32_t>(rec.pol.state);
    ev.flags = static_cast<uint32_t>(rec.pol.reason);
    ev.set_text(policy::to_string(rec.pol.reason));  // why: the transition's reason by name
    return true;
  }
  return false;
}

}  // namespace poise
