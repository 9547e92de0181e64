#pragma once
// poise's law, the default. Per plane, a target progress r = peak external torque / full_Nm
// (latched while countering, so the pose never retreats in the middle of a push), reached by a
// critically damped second-order filter,
//     p'' = w^2 (r - p) + 2 w (v_ff - p'),
// with a velocity feed-forward v_ff = gyro_ff_s * (fall rate) from the gyro while countering,
// so the pose starts moving in the cycle the body starts to rotate. Returning needs the push
// over (torque below release_fraction of its peak) AND the body still (gyro below
// still_radps): the thesis returned on falling currents alone, while the body still carried
// momentum, and swung past standing (§13.7). The return is critically damped at the slower
// omega_out with no feed-forward, and p is never driven below 0, so it never crosses standing.
// Once holding or returning, a push again needs a torque beyond again_fraction of the peak (the
// sway after a push keeps the plane sums above the onset).

#include "policy/balance/policy_config.hpp"
#include "policy/balance/response_law.hpp"

namespace poise::policy {

class DampedLaw final : public ResponseLaw {
 public:
  DampedLaw(const DampedLawSettings& s, const PoseTable& table) : s_(s), table_(table) {}
  void reset() override;
  void observe(const Estimate& est, BalanceState state, double t_in_state_s,
               BalanceSignals& sig) override;
  void advance(const Estimate& est, BalanceState state, bool entered, double dt_s) override;
  double target(int k) const { return r_[k]; }

 private:
  // The body's rotation rate towards the plane's latched fall direction (positive: falling).
  double fall_rate_radps(const Estimate& est, int k) const;
  double peak_any() const;  // the larger plane peak of the push in progress
  DampedLawSettings s_;
  const PoseTable& table_;
  std::array<double, 2> r_{};
};

}  // namespace poise::policy
