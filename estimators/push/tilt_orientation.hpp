#pragma once
// The estimator's tilt (Estimate::tilt_pitch_rad, tilt_roll_rad) as an orientation: the base
// (x forward, y left, z up) in a gravity-aligned world frame, R_WB = Ry(pitch) · Rx(−roll)
// (roll is positive towards the robot's left, a turn about −x), the estimator's own R_WP.
// Yaw is not observed and is 0. For telemetry and the exporter, which report it as
// sensor_msgs/Imu orientation.

#include <array>
#include <cmath>

namespace poise {

// w, x, y, z: (cos p/2 + j sin p/2)(cos r'/2 + i sin r'/2) with r' = −roll.
inline std::array<double, 4> tilt_quaternion_wxyz(double pitch_rad, double roll_rad) {
  const double cp = std::cos(0.5 * pitch_rad), sp = std::sin(0.5 * pitch_rad);
  const double cr = std::cos(-0.5 * roll_rad), sr = std::sin(-0.5 * roll_rad);
  return {cp * cr, cp * sr, sp * cr, -sp * sr};
}

}  // namespace poise
