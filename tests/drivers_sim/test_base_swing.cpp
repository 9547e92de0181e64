// sim::BaseSwing: the base's tilt against its pre-push tilt, measured in the base's own frame.
#include "drivers/sim/base_swing.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using Quat = std::array<double, 4>;  // w, x, y, z

Quat mul(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
Quat about(double ax, double ay, double az, double angle_rad) {
  const double s = std::sin(0.5 * angle_rad);
  return {std::cos(0.5 * angle_rad), ax * s, ay * s, az * s};
}
// A base turned by yaw about the vertical, pitched forward by pitch and rolled by roll (base to
// world: yaw, then pitch, then roll).
Quat base(double yaw_rad, double pitch_rad, double roll_rad = 0.0) {
  return mul(mul(about(0, 0, 1, yaw_rad), about(0, 1, 0, pitch_rad)), about(1, 0, 0, roll_rad));
}

TEST(BaseSwing, a_leaning_base_turned_about_the_vertical_is_not_tilted) {
  // The standing robot leans 2.3° forward; a step lands it facing 60° (and 135°) to its right.
  // Its base's z axis in the world moved by 2·lean·sin(turn/2), 2.3° and 4.2°: no tilt at all.
  for (double turn_deg : {-60.0, -135.0, 170.0}) {
    poise::sim::BaseSwing s;
    const Quat before = base(0.0, 2.3 * kDeg);
    s.add(before.data(), true);
    const Quat after = base(turn_deg * kDeg, 2.3 * kDeg);
    s.add(after.data(), false);
    EXPECT_LT(s.tilt_rad(), 1e-9) << turn_deg;
    EXPECT_LT(s.peak_rad(), 1e-9) << turn_deg;
    EXPECT_NEAR(s.turn_rad(), turn_deg * kDeg, 1e-9);
  }
}

TEST(BaseSwing, a_change_of_lean_is_its_tilt_whichever_way_the_robot_faces) {
  for (double turn_deg : {0.0, -60.0, 90.0}) {
    poise::sim::BaseSwing s;
    const Quat before = base(0.0, 2.3 * kDeg);
    s.add(before.data(), true);
    const Quat pitched = base(turn_deg * kDeg, 5.3 * kDeg);  // 3° further forward
    s.add(pitched.data(), false);
    EXPECT_NEAR(s.tilt_rad(), 3.0 * kDeg, 0.01 * kDeg) << turn_deg;
    const Quat rolled = base(turn_deg * kDeg, 2.3 * kDeg, 1.5 * kDeg);  // 1.5° to the side
    s.add(rolled.data(), false);
    EXPECT_NEAR(s.tilt_rad(), 1.5 * kDeg, 0.01 * kDeg) << turn_deg;
    EXPECT_NEAR(s.peak_rad(), 3.0 * kDeg, 0.01 * kDeg) << turn_deg;
  }
}

TEST(BaseSwing, a_swing_back_past_upright_is_measured_against_the_first_swings_direction) {
  poise::sim::BaseSwing s;
  const Quat before = base(0.0, 2.3 * kDeg);
  s.add(before.data(), true);
  // Backwards by 12°, turning 30° meanwhile, then 4° forwards past the lean, facing 80° away.
  for (int k = 0; k <= 12; ++k) {
    const Quat q = base(-2.5 * k * kDeg, (2.3 - k) * kDeg);
    s.add(q.data(), false);
  }
  const Quat past = base(-80 * kDeg, 6.3 * kDeg);
  s.add(past.data(), false);
  EXPECT_NEAR(s.peak_rad(), 12.0 * kDeg, 0.05 * kDeg);
  EXPECT_NEAR(s.opposite_rad(), 4.0 * kDeg, 0.05 * kDeg);
  EXPECT_NEAR(s.tilt_rad(), 4.0 * kDeg, 0.05 * kDeg);
}

}  // namespace
