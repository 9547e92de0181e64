#include "drivers/sim/base_swing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace poise::sim {

void BaseSwing::add(const double q[4], bool before_push) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  // The world's z axis in the base frame: the third row of the base-to-world rotation.
  const double ux = 2 * (x * z - w * y), uy = 2 * (y * z + w * x);
  // The heading: the base's x axis over the floor.
  const double heading = std::atan2(2 * (x * y + w * z), 1 - 2 * (y * y + z * z));
  if (before_push) {
    pre_x_ = ux, pre_y_ = uy, pre_heading_ = heading;
    return;
  }
  const double dx = ux - pre_x_, dy = uy - pre_y_;
  dev_ = std::hypot(dx, dy);
  if (dev_ > peak_) peak_ = dev_, peak_x_ = dx, peak_y_ = dy;
  if (peak_ > 0) opposite_ = std::max(opposite_, -(dx * peak_x_ + dy * peak_y_) / peak_);
  turn_ = std::remainder(heading - pre_heading_, 2 * std::numbers::pi);
}

}  // namespace poise::sim
