#pragma once
// How far into the balancing pose to go, cycle by cycle (docs/method.md §8.2). A law reads the
// estimate, tells the state machine what it sees (observe), then moves each plane's progress for
// the state the machine chose (advance). Two laws: the thesis's Mult law (mult_law.hpp) and poise's
// damped law (damped_law.hpp). Both RT-safe.

#include <array>
#include <cstdint>

#include "estimators/push/estimate.hpp"
#include "policy/balance/balance_state_machine.hpp"
#include "policy/balance/pose_table.hpp"

namespace poise::policy {

inline constexpr int kSagittal = 0;
inline constexpr int kCoronal = 1;

// One plane's part in the pose in progress, latched when the push is first countered.
struct PlaneDrive {
  bool engaged = false;  // this plane's pose offset takes part
  int8_t fall_dir = 0;   // as Estimate::sagittal_dir / coronal_dir at engagement
  PushRegion region = PushRegion::kNone;
  MagnitudeBin bin = MagnitudeBin::kSoft;  // only ever deepens during one push
  double peak_Nm = 0;                      // largest external torque since engagement
  double progress = 0;                     // 0 standing .. 1 the full pose
  double rate_ps = 0;                      // progress rate (damped law). Unit: [1/s]
};

class ResponseLaw {
 public:
  virtual ~ResponseLaw() = default;
  virtual void reset();
  // RT-safe: fills sig.push, sig.rising, sig.release from the estimate, given the state the
  // machine is in and how long it has been there.
  virtual void observe(const Estimate& est, BalanceState state, double t_in_state_s,
                       BalanceSignals& sig) = 0;
  // RT-safe: moves the progress for the state just chosen; entered says it was just entered.
  virtual void advance(const Estimate& est, BalanceState state, bool entered, double dt_s) = 0;

  const PlaneDrive& plane(int k) const { return plane_[k]; }
  double progress() const {
    return plane_[0].progress > plane_[1].progress ? plane_[0].progress : plane_[1].progress;
  }

 protected:
  // Latches direction, region and bin for a plane whose torque tau_Nm takes part.
  void engage(int k, const Estimate& est, double tau_Nm, const PoseTable& table);
  void deepen(int k, double tau_Nm, const PoseTable& table);
  std::array<PlaneDrive, 2> plane_{};
};

// The external torque magnitude and its rate in each plane.
inline double plane_Nm(const Estimate& e, int k) {
  return k == kSagittal ? e.sagittal_Nm : e.coronal_Nm;
}
inline double plane_rate_Nmps(const Estimate& e, int k) {
  return k == kSagittal ? e.sagittal_rate_Nmps : e.coronal_rate_Nmps;
}

}  // namespace poise::policy
