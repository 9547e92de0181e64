#include "policy/balance/damped_law.hpp"

#include <algorithm>
#include <cmath>

namespace poise::policy {

namespace {
double finite(double v) { return std::isfinite(v) ? v : 0.0; }
}  // namespace

double DampedLaw::peak_any() const { return std::max(plane_[0].peak_Nm, plane_[1].peak_Nm); }

void DampedLaw::reset() {
  ResponseLaw::reset();
  r_ = {};
}

double DampedLaw::fall_rate_radps(const Estimate& est, int k) const {
  const double dir = plane_[k].fall_dir;
  // URDF frame: a positive pitch rate (about +y) tips the top forwards (sagittal_dir +1); a
  // positive roll rate (about +x) tips it to the right (coronal_dir -1).
  return k == kSagittal ? finite(est.pitch_rate_radps) * dir : -finite(est.roll_rate_radps) * dir;
}

void DampedLaw::observe(const Estimate& est, BalanceState state, double t_in_state_s,
                        BalanceSignals& sig) {
  bool push = false, rising = false, over = false;
  const bool standing = state == BalanceState::kStanding;
  const bool countering = state == BalanceState::kCountering;
  for (int k = 0; k < 2; ++k) {
    const double tau = finite(plane_Nm(est, k)), rate = finite(plane_rate_Nmps(est, k));
    push = push || tau > s_.onset_Nm;
    // While countering: still rising. Once held or returning, only a torque beyond
    // again_fraction of the push's peak is a new push: the body's sway after a push keeps the
    // plane sums well above the onset, with a rate as noisy as a push's rise.
    const double again = standing || countering ? s_.onset_Nm
                         : plane_[k].engaged
                             ? std::max(s_.onset_Nm, s_.again_fraction * plane_[k].peak_Nm)
                             : std::max(s_.onset_Nm, s_.again_fraction * peak_any());
    rising = rising || (tau > again && rate > s_.rising_Nmps);
    if (plane_[k].engaged && tau >= s_.release_fraction * plane_[k].peak_Nm && tau > s_.onset_Nm)
      over = true;
  }
  const bool still = std::abs(finite(est.pitch_rate_radps)) < s_.still_radps &&
                     std::abs(finite(est.roll_rate_radps)) < s_.still_radps;
  sig.push = push;
  sig.rising = rising;
  sig.release =
      state == BalanceState::kHolding &&
      ((t_in_state_s >= s_.hold_min_s && !over && still) || t_in_state_s >= s_.hold_max_s);
}

void DampedLaw::advance(const Estimate& est, BalanceState state, bool, double dt_s) {
  if (state == BalanceState::kStanding || state == BalanceState::kSafe) {
    reset();
    return;
  }
  for (int k = 0; k < 2; ++k) {
    const double tau = std::max(0.0, finite(plane_Nm(est, k)));
    if (state == BalanceState::kCountering && tau > 0.5 * s_.onset_Nm) {
      engage(k, est, tau, table_);
      r_[k] = std::max(r_[k], std::min(1.0, plane_[k].peak_Nm / s_.full_Nm));
    }
  }
  const bool out = state == BalanceState::kReturning;
  const double w = out ? s_.omega_out_radps : s_.omega_in_radps;
  // Sub-steps keep the explicit integration well inside its stability bound (w*h < 0.2).
  const double dt = std::clamp(finite(dt_s), 0.0, 0.05);
  const int n = std::max(1, static_cast<int>(std::ceil(dt * w / 0.2)));
  const double h = dt / n;
  for (int k = 0; k < 2; ++k) {
    PlaneDrive& p = plane_[k];
    if (!p.engaged) continue;
    const double r = out ? 0.0 : r_[k];
    const double v_ff = state == BalanceState::kCountering
                            ? s_.gyro_ff_s * std::max(0.0, fall_rate_radps(est, k))
                            : 0.0;
    for (int i = 0; i < n; ++i) {
      const double acc = w * w * (r - p.progress) + 2.0 * w * (v_ff - p.rate_ps);
      p.rate_ps += acc * h;
      p.progress += p.rate_ps * h;
      if (p.progress > 1.0) p.progress = 1.0, p.rate_ps = std::min(p.rate_ps, 0.0);
      if (p.progress < 0.0) p.progress = 0.0, p.rate_ps = std::max(p.rate_ps, 0.0);
      // Going back, never faster than the critically damped decay from here: this is what
      // keeps the return from crossing standing even if it starts with inward velocity.
      if (out && p.rate_ps < -w * p.progress) p.rate_ps = -w * p.progress;
    }
    // The decay is asymptotic: below a thousandth of the pose the rest is one servo step.
    if (out && p.progress < 1e-3) p.progress = 0, p.rate_ps = 0;
  }
}

}  // namespace poise::policy
