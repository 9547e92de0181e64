#pragma once
// One control cycle as telemetry sees it. The RT thread fills one of these per cycle and
// pushes it into an rt::SpscRing<TelemetryRecord>; the telemetry thread (TelemetryPublisher)
// drains the ring and turns it into DDS samples. Plain, fixed-size and trivially copyable:
// filling and pushing it is a handful of stores, no allocation, no system call.

#include <array>
#include <cstdint>
#include <type_traits>

#include "drivers/io/sensor_frame.hpp"

namespace poise {

// Validity bits of the estimates. Set means valid (or, for saturation, present).
enum TelemetryEstimateBits : uint32_t {
  kEstimateTorqueValid = 1u << 0,       // tau_ext_Nm holds this cycle's estimate
  kEstimateSagittalValid = 1u << 1,     // sagittal_Nm / sagittal_rate_Nmps valid
  kEstimateCoronalValid = 1u << 2,      // coronal_Nm / coronal_rate_Nmps valid
  kEstimateOrientationValid = 1u << 3,  // tilt (and the orientation from it) valid
  kEstimateSaturated = 1u << 4,         // at least one current channel is pinned at full scale
  kEstimateBaselineReady = 1u << 5,     // the standing baseline has been captured
};

struct TelemetryRecord {
  // Cycle identity.
  uint64_t cycle = 0;  // loop cycle index, from 0
  int64_t t_ns = 0;    // loop time at the cycle's deadline (CLOCK_MONOTONIC or virtual)

  // Current sensing: the board's reading and its conversion.
  uint32_t current_seq = 0;    // the board's sequence number
  uint32_t current_flags = 0;  // SampleFlags
  uint16_t n_channels = 0;
  std::array<uint16_t, kMaxCurrentChannels> counts{};  // raw ADC counts
  std::array<double, kMaxCurrentChannels> i_A{};       // supply current. Unit: [A]

  // Output of the cycle.
  uint16_t n_joints = 0;
  std::array<double, kMaxJoints> q_cmd_rad{};  // commanded angle. Unit: [rad]

  // IMU, IMU frame. (The base's orientation is the estimator's tilt, below.)
  uint32_t imu_flags = 0;              // SampleFlags
  std::array<double, 3> gyro_radps{};  // Unit: [rad/s]
  std::array<double, 3> accel_mps2{};  // Unit: [m/s^2]

  // Estimates (estimators/push/estimate.hpp has what each one means).
  uint32_t estimate_flags = 0;                  // TelemetryEstimateBits
  uint32_t estimator_flags = 0;                 // the estimator's own EstimateFlags (problems)
  uint32_t joint_valid_mask = 0;                // bit j: tau_ext_Nm[j] valid
  uint32_t saturated_mask = 0;                  // bit c: channel c at full scale
  std::array<double, kMaxJoints> tau_ext_Nm{};  // external torque magnitude. Unit: [N m]
  double sagittal_Nm = 0.0;                     // summed sagittal external torque. Unit: [N m]
  double sagittal_rate_Nmps = 0.0;              // Unit: [N m/s]
  double coronal_Nm = 0.0;
  double coronal_rate_Nmps = 0.0;
  double sagittal_counts = 0.0;      // summed counts over the standing baseline (the thesis's)
  double coronal_counts = 0.0;
  double sagittal_counts_dif = 0.0;  // present sum minus the previous cycle's
  double coronal_counts_dif = 0.0;
  double tilt_pitch_rad = 0.0;       // positive forwards
  double tilt_roll_rad = 0.0;        // positive towards the robot's left
  double pitch_rate_radps = 0.0;     // base frame
  double roll_rate_radps = 0.0;
  double accel_fwd_mps2 = 0.0;       // specific force's change from standing, base frame
  double accel_left_mps2 = 0.0;
  double load_share_left = 0.5;      // model's share of the weight on the left foot (0..1)
  double push_Nm = 0.0;              // estimated external torque about the feet. Unit: [N m]

  // Classification and policy.
  int32_t policy_state = 0;     // BalanceState
  int32_t policy_reason = 0;    // TransitionReason, in the cycle of a transition (else 0)
  int32_t region = 0;           // PushRegion, 0 = none
  int8_t sagittal_dir = 0;      // +1 falling forward, −1 backward, 0 none
  int8_t coronal_dir = 0;       // +1 falling left, −1 right, 0 none
  uint8_t magnitude = 0;        // MagnitudeClass
  uint8_t push_height = 0;      // PushHeight: the policy's verdict on the push countered
  uint8_t push_active = 0;      // 1: a push is in progress
  uint8_t policy_transition = 0;  // 1: the policy changed state this cycle
  double pose_progress = 0.0;   // 0 = standing, 1 = fully in the balancing pose
  uint32_t safe_mode_reasons = 0;

  // Timing of this cycle.
  int64_t wake_latency_ns = 0;  // actual wake-up minus deadline
  int64_t compute_ns = 0;       // wake-up to end of the cycle's work
  int64_t loop_period_ns = 0;   // since the previous cycle's wake-up
  uint64_t overruns = 0;        // cumulative
};

static_assert(std::is_trivially_copyable_v<TelemetryRecord>);

}  // namespace poise
