#include "policy/balance/push_height.hpp"

#include <cmath>

namespace poise::policy {

void PushHeightTest::observe(const Estimate& est, int64_t t_ns, double dt_s) {
  if (!running_ || verdict_ != PushHeight::kUnknown) return;
  // Coronal: the roll rate is about +x (it tips the top to the right); towards the left is -it.
  const double p = plane_ == HeightPlane::kSagittal
                       ? est.accel_fwd_mps2 * est.pitch_rate_radps
                       : est.accel_left_mps2 * -est.roll_rate_radps;
  if (std::isfinite(p)) sum_ += p * dt_s;  // a NaN sample (flagged elsewhere) adds nothing
  if (static_cast<double>(t_ns - t0_ns_) * 1e-9 >= window_s_)
    verdict_ = sum_ < 0 ? PushHeight::kLow : PushHeight::kHigh;
}

}  // namespace poise::policy
