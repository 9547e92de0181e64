#pragma once
// The thesis's law (docs/method.md §8.2, eq. 13.9 restated): on the summed counts over the standing
// baseline of each plane, Mult = a*sqrt(rise of the sum) + b*(present sum); while the sum
// rises the pose advances by in_scale*Mult a cycle, while it falls it goes back by
// out_scale*Mult (slower). Falling forwards is called at forward_counts (350 on TigerBot),
// backwards at backward_counts (1000). Per cycle, not per second, as the thesis ran it.
// Where the lost equation leaves the return undefined (currents back at the baseline give
// Mult = 0 and the pose would never come back), the return goes on at the rate of a sum
// sitting at the threshold with a steady rise: a*sqrt(steady_counts) + b*threshold.

#include "policy/balance/policy_config.hpp"
#include "policy/balance/response_law.hpp"

namespace poise::policy {

class MultLaw final : public ResponseLaw {
 public:
  MultLaw(const ThesisLawSettings& s, const PoseTable& table) : s_(s), table_(table) {}
  void observe(const Estimate& est, BalanceState state, double t_in_state_s,
               BalanceSignals& sig) override;
  void advance(const Estimate& est, BalanceState state, bool entered, double dt_s) override;

 private:
  double threshold(int k, int8_t dir) const;
  ThesisLawSettings s_;
  const PoseTable& table_;
};

}  // namespace poise::policy
