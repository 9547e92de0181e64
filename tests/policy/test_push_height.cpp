// PushHeightTest: the sign of ∫ a_fwd·ω_pitch (coronal: a_left·ω_left) over the window after a push's detection.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "policy/balance/push_height.hpp"

using namespace poise;
using namespace poise::policy;

namespace {
constexpr int64_t kMs = 1'000'000;
Estimate shove(double accel_fwd_mps2, double pitch_rate_radps) {
  Estimate e{};
  e.accel_fwd_mps2 = accel_fwd_mps2;
  e.pitch_rate_radps = pitch_rate_radps;
  return e;
}
// Feeds e every millisecond from t0 for n cycles.
void feed(PushHeightTest& t, const Estimate& e, int64_t t0_ns, int n) {
  for (int i = 1; i <= n; ++i) t.observe(e, t0_ns + i * kMs, 1e-3);
}
}  // namespace

TEST(PushHeight, a_torso_turning_the_way_it_is_shoved_is_a_high_push_either_way) {
  for (double sign : {-1.0, 1.0}) {  // from the front (backwards) and from behind
    PushHeightTest t(0.01);
    t.start(0);
    feed(t, shove(3.0 * sign, 0.4 * sign), 0, 10);
    EXPECT_EQ(t.verdict(), PushHeight::kHigh) << sign;
  }
}

TEST(PushHeight, a_torso_turning_against_its_shove_is_a_low_push_either_way) {
  for (double sign : {-1.0, 1.0}) {
    PushHeightTest t(0.01);
    t.start(0);
    feed(t, shove(3.0 * sign, -0.4 * sign), 0, 10);
    EXPECT_EQ(t.verdict(), PushHeight::kLow) << sign;
  }
}

TEST(PushHeight, the_verdict_waits_for_the_window_then_holds_until_restarted) {
  PushHeightTest t(0.01);
  EXPECT_EQ(t.verdict(), PushHeight::kUnknown);
  feed(t, shove(3.0, -0.4), 0, 20);  // not started: nothing is judged
  EXPECT_EQ(t.verdict(), PushHeight::kUnknown);
  t.start(100 * kMs);
  feed(t, shove(3.0, -0.4), 100 * kMs, 9);
  EXPECT_EQ(t.verdict(), PushHeight::kUnknown);
  feed(t, shove(3.0, -0.4), 109 * kMs, 1);
  EXPECT_EQ(t.verdict(), PushHeight::kLow);
  feed(t, shove(3.0, 5.0), 110 * kMs, 50);  // the rebound afterwards changes nothing
  EXPECT_EQ(t.verdict(), PushHeight::kLow);
  t.start(200 * kMs);
  EXPECT_EQ(t.verdict(), PushHeight::kUnknown);
  feed(t, shove(3.0, 0.4), 200 * kMs, 10);
  EXPECT_EQ(t.verdict(), PushHeight::kHigh);
  t.clear();
  EXPECT_EQ(t.verdict(), PushHeight::kUnknown);
}

TEST(PushHeight, the_integral_decides_not_the_last_sample) {
  PushHeightTest t(0.01);
  t.start(0);
  feed(t, shove(-4.0, -0.5), 0, 8);       // high, strongly
  feed(t, shove(-4.0, 0.1), 8 * kMs, 2);  // then two weakly low samples
  EXPECT_EQ(t.verdict(), PushHeight::kHigh);
}

TEST(PushHeight, a_nan_sample_adds_nothing) {
  PushHeightTest t(0.01);
  t.start(0);
  feed(t, shove(std::numeric_limits<double>::quiet_NaN(), 0.4), 0, 5);
  feed(t, shove(3.0, -0.4), 5 * kMs, 5);
  EXPECT_EQ(t.verdict(), PushHeight::kLow);
}

TEST(PushHeight, in_the_coronal_plane_the_sideways_force_and_the_roll_rate_judge) {
  // From the left at the shoulder: the body is shoved to the right (accel_left < 0) and the
  // torso tips to the right (roll rate about +x > 0): high. At the knee the torso tips to the
  // left (< 0) as the legs are knocked to the right: low. The pitch signals do not count.
  auto side = [](double accel_left_mps2, double roll_rate_radps) {
    Estimate e{};
    e.accel_left_mps2 = accel_left_mps2;
    e.roll_rate_radps = roll_rate_radps;
    e.accel_fwd_mps2 = 3.0, e.pitch_rate_radps = -0.4;  // a sagittal test would say low
    return e;
  };
  for (double sign : {-1.0, 1.0}) {  // from the left and from the right
    PushHeightTest high(0.01, HeightPlane::kCoronal), low(0.01, HeightPlane::kCoronal);
    high.start(0), low.start(0);
    feed(high, side(-3.0 * sign, 0.4 * sign), 0, 10);
    feed(low, side(-3.0 * sign, -0.4 * sign), 0, 10);
    EXPECT_EQ(high.verdict(), PushHeight::kHigh) << sign;
    EXPECT_EQ(low.verdict(), PushHeight::kLow) << sign;
  }
}
