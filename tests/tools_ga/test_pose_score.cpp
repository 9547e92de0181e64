#include <gtest/gtest.h>

#include <cmath>

#include "tools/ga/pose_score.hpp"

namespace poise::ga {
namespace {

TEST(PoseScore, still_robot_scores_only_its_current) {
  PoseScore s({}, 0.2, 2.2);
  for (int k = 0; k <= 2200; ++k) s.add(k * 1e-3, 0.0, 0.0, 2.0, false);
  EXPECT_DOUBLE_EQ(s.objective(), 0.1 * 2.0 / 10.0);
  EXPECT_FALSE(s.fallen());
}

TEST(PoseScore, gyro_term_is_rms_of_roll_and_pitch_in_the_window_clipped_at_the_limit) {
  PoseScoreConfig c;
  c.current_weight = 0.0;
  PoseScore s(c, 0.2, 2.2);
  for (int k = 0; k <= 2200; ++k) {
    const double t = k * 1e-3;
    // Large rates before the window must not count; inside it |w| = 0.5 rad/s, any sign.
    const double w = t < 1.7 ? 50.0 : 0.5 * ((k % 2) ? 1.0 : -1.0);
    s.add(t, w * 0.6, w * 0.8, 0.0, false);
  }
  EXPECT_NEAR(s.gyro_rms_radps(), 0.5, 1e-12);
  EXPECT_NEAR(s.objective(), 0.25, 1e-12);
  PoseScore wild(c, 0.2, 2.2);
  for (int k = 0; k <= 2200; ++k) wild.add(k * 1e-3, 9.0, 0.0, 0.0, false);
  EXPECT_DOUBLE_EQ(wild.objective(), 1.0);
}

TEST(PoseScore, any_fall_is_worse_than_any_stand_and_a_later_fall_less_bad) {
  PoseScore stand({}, 0.2, 2.2), early({}, 0.2, 2.2), late({}, 0.2, 2.2);
  for (int k = 0; k <= 2200; ++k) {
    const double t = k * 1e-3;
    stand.add(t, 30.0, 30.0, 100.0, false);  // the worst possible stand
    early.add(t, 0.0, 0.0, 0.0, t >= 0.5);
    late.add(t, 0.0, 0.0, 0.0, t >= 2.0);
  }
  EXPECT_DOUBLE_EQ(stand.objective(), 1.1);
  EXPECT_NEAR(early.objective(), 2.0 + 1.7 / 2.0, 1e-9);
  EXPECT_NEAR(late.objective(), 2.0 + 0.2 / 2.0, 1e-9);
  EXPECT_LT(stand.objective(), late.objective());
  EXPECT_LT(late.objective(), early.objective());
}

}  // namespace
}  // namespace poise::ga
