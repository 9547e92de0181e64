#pragma once
// What the estimators hand the policy each cycle (the contract between estimators/ and
// policy/, and what telemetry and the report see). Plain, fixed-size, trivially copyable.
// Filled by the estimator's step(); read by the policy's step(), the pipeline and telemetry.

#include <array>
#include <cstdint>
#include <type_traits>

#include "drivers/io/sensor_frame.hpp"

namespace poise {

// Why an estimate may not be trusted. Zero means valid; the policy takes its safe stance on
// any of the kEstimateUnsafe bits.
enum EstimateFlags : uint32_t {
  kEstCurrentMissing = 1u << 0,  // no current sample yet
  kEstCurrentStale = 1u << 1,    // current sample older than the configured age
  kEstCurrentCorrupt = 1u << 2,  // NaN / out-of-range counts
  kEstImuMissing = 1u << 3,
  kEstImuStale = 1u << 4,
  kEstSaturated = 1u << 5,         // at least one channel pinned at full scale (see saturated)
  kEstBaselineLearning = 1u << 6,  // standing baseline not learned yet
  kEstFallen = 1u << 7,            // the robot is falling or lying: nothing to balance
  kEstFootSlip = 1u << 8,          // a foot slipped: the current spike is not a push
  kEstImuCorrupt = 1u << 9,        // NaN / infinite IMU values
  kEstOffCentre = 1u << 10,        // one foot carries most of the weight (load_share_left): the
                                   // location patterns hold only from a centred stance
                                   // (docs/method.md §7.4)
  kEstWithdrawn = 1u << 11,        // the event in progress is not a push: its estimated
                                   // magnitude is not above the onset threshold (a rebound,
                                   // the answer to an earlier push); retracted as a foot slip is
  kEstimateUnsafe = kEstCurrentMissing | kEstCurrentStale | kEstCurrentCorrupt | kEstImuMissing |
                    kEstImuStale | kEstImuCorrupt | kEstFallen,
};

enum class PushRegion : uint8_t {
  kNone = 0,
  kR1,
  kR2,
  kR3,
  kR4,
  kR5,
  kR6,
  kR7,
  kR8,
  kR9,
  kR10,
};

enum class MagnitudeClass : uint8_t { kNone = 0, kSoft, kMedium, kHard };

struct Estimate {
  int64_t t_ns = 0;  // loop time of the cycle
  uint32_t flags = kEstCurrentMissing | kEstImuMissing | kEstBaselineLearning;  // EstimateFlags

  // Per current-sense channel, the board's channel order.
  uint16_t n_channels = 0;
  std::array<double, kMaxCurrentChannels> current_A{};        // supply current. Unit: [A]
  std::array<double, kMaxCurrentChannels> delta_current_A{};  // over the standing baseline
  uint32_t saturated_mask = 0;                                // bit c: channel c at 1023

  // Per joint, the robot description's joint order.
  uint16_t n_joints = 0;
  std::array<double, kMaxJoints> tau_gravity_Nm{};  // model gravity torque, signed
  std::array<double, kMaxJoints> tau_ext_Nm{};  // |current torque| − |gravity|, ≥ 0 lower bound

  // The thesis's three numbers a cycle, per plane (docs/method.md §5.2), in N·m and in summed
  // counts over the standing baseline (the thesis's own unit, for its 350/1000 thresholds).
  double sagittal_Nm = 0, coronal_Nm = 0;                // external torque magnitude
  double sagittal_rate_Nmps = 0, coronal_rate_Nmps = 0;  // its rate. Unit: [N·m/s]
  double sagittal_counts = 0, sagittal_counts_prev = 0, sagittal_counts_dif = 0;
  double coronal_counts = 0, coronal_counts_prev = 0, coronal_counts_dif = 0;

  // Direction of the fall from the gyro (docs/method.md §6): +1 forwards / −1 backwards (pitch),
  // +1 towards the robot's left / −1 right (roll), 0 none.
  int8_t sagittal_dir = 0;
  int8_t coronal_dir = 0;
  double pitch_rate_radps = 0, roll_rate_radps = 0;  // base frame
  // From the accelerometer + gyro: pitch positive forwards (about +y), roll positive towards
  // the robot's left (about −x, the sense of coronal_dir).
  double tilt_pitch_rad = 0, tilt_roll_rad = 0;
  // The specific force's change from the standing one, base frame: positive forwards and
  // towards the robot's left. With the rates it tells a push that tips the whole body (the
  // torso turns the way it is shoved) from one low on the legs (they are driven out from under
  // the torso, which turns against its shove). Unit: [m/s^2]
  double accel_fwd_mps2 = 0, accel_left_mps2 = 0;
  double load_share_left = 0.5;  // the model's share of the weight on the left foot (0..1)

  // Classification of the push in progress (kNone when quiet).
  PushRegion region = PushRegion::kNone;
  MagnitudeClass magnitude = MagnitudeClass::kNone;
  double push_Nm = 0;         // estimated external torque about the feet
  bool push_active = false;   // a push is in progress
  bool push_onset = false;    // true in the one cycle where a new push was detected
  int64_t push_onset_ns = 0;  // when the push in progress began (detection time)

  // How many times the standing baseline the currents are read against has been learned: 1 once
  // it is learned at start-up, one more each time the estimator learns it again in a new stance
  // (docs/estimation.md, "A new stance"). After a step the policy counters pushes again once it
  // grew (docs/policy.md, "Step answers"). 0 from an estimate with no current baseline (IMU-only).
  uint32_t baseline_learnings = 0;
};

static_assert(std::is_trivially_copyable_v<Estimate>);

}  // namespace poise
