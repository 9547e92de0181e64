#pragma once
// The policy's names for its states, its transitions' reasons and its push-height verdict:
// the one table of each, for the report, telemetry's readers, the exporter and the plots.
// Header-only so that tools need no policy library to print them.

#include <string_view>

#include "policy/balance/policy_output.hpp"

namespace poise {

inline constexpr const char* to_string(BalanceState s) {
  switch (s) {
    case BalanceState::kStanding:
      return "standing";
    case BalanceState::kCountering:
      return "countering";
    case BalanceState::kHolding:
      return "holding";
    case BalanceState::kReturning:
      return "returning";
    case BalanceState::kSafe:
      return "safe";
    case BalanceState::kStepping:
      return "stepping";
    case BalanceState::kLanding:
      return "landing";
  }
  return "invalid";
}

inline constexpr const char* to_string(TransitionReason r) {
  switch (r) {
    case TransitionReason::kNone:
      return "none";
    case TransitionReason::kPushDetected:
      return "push_detected";
    case TransitionReason::kCurrentsSteady:
      return "currents_steady";
    case TransitionReason::kCurrentsFalling:
      return "currents_falling";
    case TransitionReason::kBackAtStance:
      return "back_at_stance";
    case TransitionReason::kPushAgain:
      return "push_again";
    case TransitionReason::kEstimateInvalid:
      return "estimate_invalid";
    case TransitionReason::kEstimateRecovered:
      return "estimate_recovered";
    case TransitionReason::kFallen:
      return "fallen";
    case TransitionReason::kCaptureOutside:
      return "capture_outside";
    case TransitionReason::kFootPlaced:
      return "foot_placed";
    case TransitionReason::kLandedStill:
      return "landed_still";
    case TransitionReason::kLandedTimeout:
      return "landed_timeout";
    case TransitionReason::kHardPush:
      return "hard_push";
    case TransitionReason::kLandingPlayed:
      return "landing_played";
  }
  return "invalid";
}

inline constexpr const char* to_string(PushHeight h) {
  switch (h) {
    case PushHeight::kUnknown:
      return "unknown";
    case PushHeight::kHigh:
      return "high";
    case PushHeight::kLow:
      return "low";
  }
  return "invalid";
}

// How many codes each enum has: the name tables above end there.
inline constexpr int kBalanceStateCount = 7;
static_assert(std::string_view(to_string(BalanceState{kBalanceStateCount - 1})) != "invalid");
static_assert(std::string_view(to_string(BalanceState{kBalanceStateCount})) == "invalid");
inline constexpr int kTransitionReasonCount = 15;
static_assert(std::string_view(to_string(TransitionReason{kTransitionReasonCount - 1})) !=
              "invalid");
static_assert(std::string_view(to_string(TransitionReason{kTransitionReasonCount})) == "invalid");
inline constexpr int kPushHeightCount = 3;
static_assert(std::string_view(to_string(PushHeight{kPushHeightCount - 1})) != "invalid");
static_assert(std::string_view(to_string(PushHeight{kPushHeightCount})) == "invalid");

}  // namespace poise
