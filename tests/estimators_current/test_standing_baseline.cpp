#include <gtest/gtest.h>

#include <cmath>

#include "estimators/current/standing_baseline.hpp"

namespace poise::est {
namespace {

std::array<double, kMaxCurrentChannels> all(double v) {
  std::array<double, kMaxCurrentChannels> x{};
  x.fill(v);
  return x;
}

constexpr int64_t kMs = 1'000'000;

TEST(StandingBaseline, learns_the_mean_of_the_start_up_window) {
  StandingBaseline b;
  b.init({2, 0.5, 20.0});
  for (int k = 0; k <= 500; ++k) {
    EXPECT_FALSE(b.learned());
    b.update(all(k % 2 == 0 ? 0.3 : 0.5), k * kMs, true, 0);
  }
  EXPECT_TRUE(b.learned());
  EXPECT_NEAR(b.mean(0), 0.4, 1e-3);
}

TEST(StandingBaseline, ignores_saturated_samples_while_learning) {
  StandingBaseline b;
  b.init({2, 0.1, 20.0});
  for (int k = 0; k <= 100; ++k)
    b.update(all(k < 50 ? 0.3 : 3.1), k * kMs, true, k < 50 ? 0 : 0b10u);
  EXPECT_NEAR(b.mean(1), 0.3, 1e-12);
  EXPECT_GT(b.mean(0), 1.0);
}

TEST(StandingBaseline, tracks_slowly_only_while_quiet) {
  StandingBaseline b;
  b.init({1, 0.1, 10.0});
  int64_t t = 0;
  for (; t <= 100 * kMs; t += kMs) b.update(all(0.3), t, true, 0);
  ASSERT_TRUE(b.learned());
  // A push (not quiet) of 2 s leaves the baseline where it was.
  for (int k = 0; k < 2000; ++k, t += kMs) b.update(all(1.5), t, false, 0);
  EXPECT_NEAR(b.mean(0), 0.3, 1e-12);
  // A real change in the standing current, while quiet, is followed with tau = 10 s.
  for (int k = 0; k < 10000; ++k, t += kMs) b.update(all(0.5), t, true, 0);
  EXPECT_NEAR(b.mean(0), 0.3 + 0.2 * (1.0 - std::exp(-1.0)), 2e-3);
}

}  // namespace
}  // namespace poise::est
