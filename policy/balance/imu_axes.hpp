#pragma once
// The estimator's IMU signals in the URDF's joint senses: pitch about +y (positive tips the top
// forwards), roll about +x (positive tips the top to the right, -y). The estimator's
// tilt_roll_rad is integrated as "positive towards the robot's left" (estimators/push: the
// roll rate about +x is subtracted), the sense of coronal_dir, so the roll tilt about +x is its
// negative. Non-finite values read as 0 (faults are flagged elsewhere; a NaN must not move a
// joint). RT-safe.

#include <cmath>

#include "estimators/push/estimate.hpp"

namespace poise::policy {

inline double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }
inline double pitch_tilt_rad(const Estimate& e) { return finite_or_zero(e.tilt_pitch_rad); }
inline double roll_tilt_rad(const Estimate& e) { return -finite_or_zero(e.tilt_roll_rad); }
inline double pitch_rate_radps(const Estimate& e) { return finite_or_zero(e.pitch_rate_radps); }
inline double roll_rate_radps(const Estimate& e) { return finite_or_zero(e.roll_rate_radps); }

// The tilt while standing, low-passed with time constant tau_s; the first sample sets it.
struct TiltReference {
  bool init = false;
  double pitch_rad = 0, roll_rad = 0;
  void track(const Estimate& e, double dt_s, double tau_s) {
    const double p = pitch_tilt_rad(e), r = roll_tilt_rad(e);
    if (!init) {
      pitch_rad = p, roll_rad = r, init = true;
      return;
    }
    const double k = dt_s > 0 ? dt_s / (tau_s + dt_s) : 0.0;
    pitch_rad += k * (p - pitch_rad);
    roll_rad += k * (r - roll_rad);
  }
};

}  // namespace poise::policy
