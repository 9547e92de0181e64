#pragma once
// Every state transition a controller reports (PolicyOutput::transition), with its reason, kept in
// a fixed array for the end-of-run report (poised --report: policy_transitions). RT-safe: record()
// copies into preallocated storage and counts what no longer fits.

#include <array>
#include <cstddef>
#include <cstdint>

#include "policy/balance/policy_output.hpp"

namespace poise::policy {

struct TransitionEntry {
  int64_t t_ns = 0;
  BalanceState from = BalanceState::kStanding, to = BalanceState::kStanding;
  TransitionReason reason = TransitionReason::kNone;
};

class TransitionLog {
 public:
  static constexpr std::size_t kCapacity = 512;
  void record(const PolicyOutput& o) {
    if (!o.transition) return;
    if (n_ < kCapacity)
      e_[n_++] = {o.t_ns, o.prev_state, o.state, o.reason};
    else
      ++dropped_;
  }
  std::size_t size() const { return n_; }
  const TransitionEntry& operator[](std::size_t i) const { return e_[i]; }
  uint64_t dropped() const { return dropped_; }

 private:
  std::array<TransitionEntry, kCapacity> e_{};
  std::size_t n_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace poise::policy
