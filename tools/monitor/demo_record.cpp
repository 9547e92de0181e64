#include "tools/monitor/demo_record.hpp"

#include "estimators/current/channel_calibration.hpp"

namespace poise::demo {

void make_demo_record(uint64_t cycle, int64_t t_ns, TelemetryRecord& r) {
  const auto c = static_cast<uint32_t>(cycle & 0xffffffffu);
  r.cycle = cycle;
  r.t_ns = t_ns;
  r.current_seq = c;
  r.current_flags = 0;
  r.n_channels = kDemoChannels;
  for (int i = 0; i < kMaxCurrentChannels; ++i) {
    const auto k = static_cast<uint32_t>(i);
    r.counts[i] = i < kDemoChannels ? static_cast<uint16_t>((c * 7u + k * 131u) % 1024u) : 0;
    r.i_A[i] = est::ChannelCalibration{}.amps(r.counts[i]);  // the thesis board's chain
  }
  r.n_joints = kDemoJoints;
  for (int j = 0; j < kMaxJoints; ++j) {
    const double x = static_cast<double>((c + static_cast<uint32_t>(j) * 17u) % 1000u);
    r.q_cmd_rad[j] = j < kDemoJoints ? (x - 500.0) * 1e-3 : 0.0;
    r.tau_ext_Nm[j] = j < kDemoJoints ? x * 1e-3 : 0.0;
  }
  r.imu_flags = 0;
  r.gyro_radps = {c * 1e-6, -(c * 2e-6), 0.25};
  r.accel_mps2 = {0.0, 0.0, 9.81 + (c % 10) * 0.01};
  r.estimate_flags = kEstimateTorqueValid | kEstimateSagittalValid | kEstimateCoronalValid |
                     kEstimateOrientationValid;
  r.joint_valid_mask = (1u << kDemoJoints) - 1u;
  r.sagittal_Nm = (c % 500) * 0.01;
  r.sagittal_rate_Nmps = (c % 2 == 0) ? 1.0 : -1.0;
  r.coronal_Nm = (c % 300) * 0.01;
  r.coronal_rate_Nmps = 0.5;
  r.sagittal_counts = (c % 700) * 1.0;
  r.coronal_counts = (c % 400) * 1.0;
  r.sagittal_counts_dif = (c % 2 == 0) ? 3.0 : -3.0;
  r.coronal_counts_dif = 1.0;
  r.tilt_pitch_rad = ((c % 200u) * 1e-3) - 0.1;
  r.tilt_roll_rad = 0.05 - ((c % 100u) * 1e-3);
  r.pitch_rate_radps = (c % 50u) * 1e-2;
  r.roll_rate_radps = -0.25;
  r.accel_fwd_mps2 = (c % 30u) * 0.1;
  r.accel_left_mps2 = -((c % 20u) * 0.1);
  r.load_share_left = 0.5 + (c % 10u) * 0.01;
  r.push_Nm = (c % 800) * 0.01;
  r.estimator_flags = c % 3u == 0 ? 0u : (1u << 8);
  r.saturated_mask = c % 5u == 0 ? 1u : 0u;
  r.policy_state = static_cast<int32_t>((c / 1000u) % 5u);
  r.policy_transition = c % 1000u == 0 ? 1 : 0;
  r.policy_reason = r.policy_transition ? static_cast<int32_t>(1 + (c / 1000u) % 8u) : 0;
  r.region = static_cast<int32_t>(c % 11u);
  r.sagittal_dir = static_cast<int8_t>(static_cast<int>(c % 3u) - 1);
  r.coronal_dir = static_cast<int8_t>(static_cast<int>((c / 3u) % 3u) - 1);
  r.magnitude = static_cast<uint8_t>(c % 4u);
  r.push_height = static_cast<uint8_t>(c % 3u);
  r.push_active = c % 7u < 3u ? 1 : 0;
  r.pose_progress = (c % 1000u) * 1e-3;
  r.safe_mode_reasons = 0;
  r.wake_latency_ns = 1000 + static_cast<int64_t>(c % 97u);
  r.compute_ns = 20000 + static_cast<int64_t>(c % 89u);
  r.loop_period_ns = 1000000;
  r.overruns = cycle / 100000;
}

void make_demo_event(uint64_t cycle, int64_t t_ns, TelemetryEvent& e) {
  const auto c = static_cast<uint32_t>(cycle & 0xffffffffu);
  e = TelemetryEvent{};
  e.cycle = cycle;
  e.t_ns = t_ns;
  e.kind = TelemetryEventKind::kPolicyTransition;
  e.from_state = static_cast<int32_t>(c % 5u);
  e.to_state = static_cast<int32_t>((c + 1u) % 5u);
  e.reason = static_cast<uint8_t>(1u + c % 8u);
  e.magnitude_Nm = (c % 1000u) * 0.01;
  e.set_text("demo transition");
}

}  // namespace poise::demo
