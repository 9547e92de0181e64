#pragma once
// standing -> countering -> holding -> returning -> standing, and safe from anywhere
// (docs/method.md §8.3, docs/architecture.md "Safety"); with a capture step (capture_step.hpp):
// any of the first four -> stepping -> landing -> returning. The response laws decide what the
// signals mean; this class only orders the states and records why each transition happened.
// RT-safe.

#include <cstdint>

#include "policy/balance/policy_output.hpp"

namespace poise::policy {

// What the law and the limiter saw this cycle.
struct BalanceSignals {
  bool unsafe = false;     // an kEstimateUnsafe bit other than kEstFallen
  bool fallen = false;     // kEstFallen
  bool recovered = false;  // valid for the configured number of cycles, and at the stance
  bool push = false;       // a push strong enough to counter
  bool rising = false;     // the push is still growing
  bool release = false;    // the push is over and the body is still: go back
  bool at_stance = false;  // the command is back at the standing pose (approach done)
  // The capture step (capture_step.hpp): started, foot placed, landed (still or timed out).
  bool step = false, placed = false, landed = false, landed_timeout = false;
  // A step-table answer (step_table.hpp): it starts (stepping), its landing key is reached
  // (landing → returning); its lunge reached is `placed`.
  bool answer = false, played = false;
};

class BalanceStateMachine final {
 public:
  void reset(int64_t t_ns) { state_ = BalanceState::kStanding, since_ns_ = t_ns; }
  // Advances one cycle; fills out.state, prev_state, transition, reason.
  void step(const BalanceSignals& s, int64_t t_ns, PolicyOutput& out);
  BalanceState state() const { return state_; }
  int64_t since_ns() const { return since_ns_; }  // entry time of the current state

 private:
  BalanceState state_ = BalanceState::kStanding;
  int64_t since_ns_ = 0;
};

}  // namespace poise::policy
