#pragma once
// Fallen or not, from the IMU's tilt and rate (docs/method.md §7.4): tilted beyond
// fall_tilt_rad or turning faster than fall_rate_radps, latched until the body has been upright
// (half of each bound) for kUpright_s. The one test both estimators (the current-based one and
// the IMU-only one) flag kEstFallen by. Plain value type; step() is RT-safe.

#include <cmath>

#include "estimators/push/estimator_config.hpp"

namespace poise::est {

struct FallTest {
  static constexpr double kUpright_s = 1.0;  // upright this long after a fall: not fallen
  bool fallen = false;
  double upright_s = 0;

  // RT-safe. tilt and rate: the body's tilt from standing upright and its turn rate, each the
  // norm of the pitch and roll parts. Unit: [rad], [rad/s], [s]
  bool step(const EstimatorConfig& cfg, double tilt_rad, double rate_radps, double dt_s) {
    if (tilt_rad > cfg.fall_tilt_rad || rate_radps > cfg.fall_rate_radps) {
      fallen = true;
      upright_s = 0;
    } else if (fallen && tilt_rad < 0.5 * cfg.fall_tilt_rad &&
               rate_radps < 0.5 * cfg.fall_rate_radps) {
      upright_s += dt_s;
      if (upright_s >= kUpright_s) fallen = false;
    }
    return fallen;
  }
};

}  // namespace poise::est
