#pragma once
// What the policy hands the output stage each cycle. Plain, fixed-size, trivially copyable.

#include <array>
#include <cstdint>
#include <type_traits>

#include "drivers/io/sensor_frame.hpp"

namespace poise {

// Codes are published (telemetry's policy_state): new states go at the end.
enum class BalanceState : uint8_t {
  kStanding = 0,
  kCountering,
  kHolding,
  kReturning,
  kSafe,
  kStepping,  // a capture step's swing: one foot in the air (capture_step.hpp)
  kLanding,   // both feet down after the step, re-centring over them
};

// Why the state machine moved (recorded with every transition).
enum class TransitionReason : uint8_t {
  kNone = 0,
  kPushDetected,      // standing → countering
  kCurrentsSteady,    // countering → holding (the sum stopped rising)
  kCurrentsFalling,   // holding → returning
  kBackAtStance,      // returning → standing
  kPushAgain,         // holding/returning → countering
  kEstimateInvalid,   // any → safe
  kEstimateRecovered, // safe → standing
  kFallen,            // any → safe
  kCaptureOutside,    // standing/countering/holding/returning → stepping: the capture point left
                      // what the stance can hold
  kFootPlaced,        // stepping → landing
  kLandedStill,       // landing → returning (the return step): the body came to rest
  kLandedTimeout,     // landing → returning: still moving after step.settle_max_s
  kHardPush,          // standing/countering → stepping: a hard chest push the step table
                      // answers (its pitch rate towards the fall beyond the table's trigger)
  kLandingPlayed,     // landing → returning: the answer's landing key is reached
};

// Whether the push being countered was judged high on the body (it tips the whole body) or
// low (it drives the legs out from under the torso); push_height.hpp decides.
enum class PushHeight : uint8_t { kUnknown = 0, kHigh, kLow };

struct PolicyOutput {
  int64_t t_ns = 0;
  BalanceState state = BalanceState::kStanding;
  BalanceState prev_state = BalanceState::kStanding;
  TransitionReason reason = TransitionReason::kNone;  // set in the cycle of a transition
  bool transition = false;
  PushHeight push_height = PushHeight::kUnknown;  // the policy's verdict on the push countered
  double progress = 0;  // 0 = standing pose, 1 = the full balancing pose

  // Joint targets for this cycle, the description's joint order, within joint and rate
  // limits (the interpolation stage guarantees it).
  uint16_t n_joints = 0;
  std::array<double, kMaxJoints> q_target_rad{};
};

static_assert(std::is_trivially_copyable_v<PolicyOutput>);

}  // namespace poise
