#pragma once
// Is a detected sagittal push high (it tips the whole body about the feet) or low (on the
// legs or the pelvis: it drives them out from under the torso)? A shove above the body's centre
// of percussion turns the torso the way it accelerates it; a shove below turns the torso
// against its acceleration, because the body under it moves first. So over a short window from
// the push's detection, the sign of the integral of (forward specific force change × forward
// pitch rate) says which. poise uses the answer to keep its ankle damping off for low pushes:
// there the torso's rate is not the body's fall, and damping it at the ankles pushes the
// centre of mass the wrong way (docs/policy.md, "Body feedback and low pushes").
// The same test in the coronal plane (the sideways specific force × the roll rate towards the
// robot's left) tells a push at the side of the shoulder from one at the side of the knee, for
// the step answers (step_table.hpp), long before the estimator classifies the region.
// RT-safe: no allocation.

#include <cstdint>

#include "estimators/push/estimate.hpp"
#include "policy/balance/policy_output.hpp"  // PushHeight

namespace poise::policy {

enum class HeightPlane : uint8_t { kSagittal = 0, kCoronal };

class PushHeightTest final {
 public:
  explicit PushHeightTest(double window_s, HeightPlane plane = HeightPlane::kSagittal)
      : window_s_(window_s), plane_(plane) {}
  // A new push was detected at t_ns: the verdict is unknown until window_s has passed.
  void start(int64_t t_ns) {
    t0_ns_ = t_ns, sum_ = 0, verdict_ = PushHeight::kUnknown, running_ = true;
  }
  void clear() { running_ = false, verdict_ = PushHeight::kUnknown; }
  // Each cycle while the push is countered; dt_s is the cycle's length.
  void observe(const Estimate& est, int64_t t_ns, double dt_s);
  PushHeight verdict() const { return verdict_; }

 private:
  double window_s_;
  HeightPlane plane_;
  int64_t t0_ns_ = 0;
  double sum_ = 0;  // ∫ a_fwd·ω_pitch dt (coronal: a_left·ω_left) over the window. [m/s·rad/s]
  PushHeight verdict_ = PushHeight::kUnknown;
  bool running_ = false;
};

}  // namespace poise::policy
