#pragma once
// One servo's angle ↔ pulse mapping: the one both the SSC-32 driver and the simulated servos
// use, built from the robot description by RobotModel::servo_map (the robot YAML's `servo:`
// block, each joint's sign and offset):
//
//   pulse_us = round(neutral_us + sign · us_per_rad · (q_rad − offset_rad)), within [min_us, max_us]
//
// Angles in the description's joint convention (q = 0 at the zero pose). Header-only, RT-safe.
// No joint limits here: the pipeline's output limiter keeps every command within the model's
// joint limits, which lie inside [min_us, max_us], so the pulse range is never exceeded in
// operation; a driver counts it when it is (ServoPulse::clamped), as a broken invariant.

#include <algorithm>
#include <cmath>

namespace poise {

struct ServoPulseMap {
  double neutral_us = 1500.0;  // pulse width at q = offset_rad
  double us_per_rad = 636.62;  // 2000 us over 180 degrees
  double min_us = 500.0, max_us = 2500.0;
  int sign = 1;  // servo rotation sense relative to the joint axis
  double offset_rad = 0.0;
};

struct ServoPulse {
  int us = 0;
  bool clamped = false;  // the angle maps outside [min_us, max_us]
  bool held = false;     // the angle is not finite: last_us is held
};

// A non-finite angle holds last_us (the pulse the servo has now). Holding, not the neutral
// pulse: the servo stands where the last finite command put it, and the neutral pulse would
// swing the joint to its calibration zero at the servo's full speed (a bent knee snapping
// straight under load). The output limiter holds the last command for a NaN too, so the whole
// chain agrees: NaN means "no new command".
inline ServoPulse servo_pulse_us(const ServoPulseMap& m, double q_rad, int last_us) {
  ServoPulse p;
  if (!std::isfinite(q_rad)) {
    p.us = last_us;
    p.held = true;
    return p;
  }
  const double pw = std::round(m.neutral_us + m.sign * m.us_per_rad * (q_rad - m.offset_rad));
  const double c = std::clamp(pw, m.min_us, m.max_us);
  p.clamped = c != pw;
  p.us = static_cast<int>(c);
  return p;
}

// The angle a pulse commands (the inverse, unrounded).
inline double servo_angle_rad(const ServoPulseMap& m, double pulse_us) {
  return m.offset_rad + (pulse_us - m.neutral_us) / (m.sign * m.us_per_rad);
}

}  // namespace poise
