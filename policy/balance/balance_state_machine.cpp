#include "policy/balance/balance_state_machine.hpp"

namespace poise::policy {

void BalanceStateMachine::step(const BalanceSignals& s, int64_t t_ns, PolicyOutput& out) {
  BalanceState next = state_;
  TransitionReason why = TransitionReason::kNone;
  if (state_ != BalanceState::kSafe && (s.fallen || s.unsafe)) {
    next = BalanceState::kSafe;
    why = s.fallen ? TransitionReason::kFallen : TransitionReason::kEstimateInvalid;
  } else if ((s.step || s.answer) && state_ != BalanceState::kSafe &&
             state_ != BalanceState::kStepping && state_ != BalanceState::kLanding) {
    next = BalanceState::kStepping;
    why = s.answer ? TransitionReason::kHardPush : TransitionReason::kCaptureOutside;
  } else {
    switch (state_) {
      case BalanceState::kStepping:
        if (s.placed) next = BalanceState::kLanding, why = TransitionReason::kFootPlaced;
        break;
      case BalanceState::kLanding:
        if (s.landed)
          next = BalanceState::kReturning, why = TransitionReason::kLandedStill;
        else if (s.landed_timeout)
          next = BalanceState::kReturning, why = TransitionReason::kLandedTimeout;
        else if (s.played)
          next = BalanceState::kReturning, why = TransitionReason::kLandingPlayed;
        break;
      case BalanceState::kSafe:
        if (s.recovered) next = BalanceState::kStanding, why = TransitionReason::kEstimateRecovered;
        break;
      case BalanceState::kStanding:
        if (s.push) next = BalanceState::kCountering, why = TransitionReason::kPushDetected;
        break;
      case BalanceState::kCountering:
        if (!s.rising) next = BalanceState::kHolding, why = TransitionReason::kCurrentsSteady;
        break;
      case BalanceState::kHolding:
        if (s.rising)
          next = BalanceState::kCountering, why = TransitionReason::kPushAgain;
        else if (s.release)
          next = BalanceState::kReturning, why = TransitionReason::kCurrentsFalling;
        break;
      case BalanceState::kReturning:
        if (s.rising)
          next = BalanceState::kCountering, why = TransitionReason::kPushAgain;
        else if (s.at_stance)
          next = BalanceState::kStanding, why = TransitionReason::kBackAtStance;
        break;
    }
  }
  out.prev_state = state_;
  out.transition = next != state_;
  out.reason = out.transition ? why : TransitionReason::kNone;
  if (out.transition) state_ = next, since_ns_ = t_ns;
  out.state = state_;
}

}  // namespace poise::policy
