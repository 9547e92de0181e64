// The thesis's qualitative results (§13.2, §13.5; docs/method.md §7), each as it shows in the
// simulated robot's ADC counts while the robot holds its standing pose under the servo model.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/drivers_sim/sim_test_support.hpp"

namespace poise::sim::test {
namespace {

constexpr double kPush = 1.0;    // push time, s (after 1 s of standing)
constexpr double kWindow = 0.6;  // where the increments are looked for, s

double inc(const SimRun& run, const std::string& joint) {
  return increment(run, channel_of(shipped_config(), joint), kPush, kWindow);
}

// The figures docs/sim.md quotes: every channel's increment, one line.
void print_increments(const char* what, const SimRun& run) {
  std::printf("  %s increments (counts):", what);
  for (const char* j : {"LAL", "RAL", "LK", "RK", "LH", "RH", "LAR", "RAR", "LLR", "RLR", "WY"}) {
    std::printf(" %s=%.0f", j, inc(run, j));
  }
  std::printf("\n");
}

TEST(ThesisPatterns, standing_knees_draw_the_most_current) {
  const SimRun run = run_standing(shipped_config(), {}, 1.0);
  std::printf("  standing mean counts:");
  for (int c = 0; c < static_cast<int>(run.counts[0].size()); ++c) {
    std::printf(" %d", static_cast<int>(mean_counts(run, c, 0.0, 1.0)));
  }
  std::printf("  (board channel order)\n");
  const int lk = channel_of(shipped_config(), "LK");
  const int rk = channel_of(shipped_config(), "RK");
  const double knee = std::min(mean_counts(run, lk, 0.0, 1.0), mean_counts(run, rk, 0.0, 1.0));
  for (int c = 0; c < static_cast<int>(run.counts[0].size()); ++c) {
    if (c == lk || c == rk) continue;
    EXPECT_GT(knee, 2.0 * mean_counts(run, c, 0.0, 1.0)) << "channel " << c;
  }
  EXPECT_FALSE(run.truth.fallen);
}

TEST(ThesisPatterns, r1_chest_push_raises_both_ankle_lifts_more_than_both_hips) {
  const SimRun run = run_standing(shipped_config(), {"R1:soft@1.0"}, kPush + kWindow);
  print_increments("R1:soft@1.0", run);
  const double ankles = std::min(inc(run, "LAL"), inc(run, "RAL"));
  const double hips = std::max(inc(run, "LH"), inc(run, "RH"));
  EXPECT_GT(hips, 10.0) << "the push must be seen at all";
  EXPECT_GT(ankles, 1.5 * hips);
  // Both legs alike (a centred push): the two ankle lifts within 20 % of each other.
  EXPECT_NEAR(inc(run, "LAL"), inc(run, "RAL"), 0.2 * ankles);
}

TEST(ThesisPatterns, r5_right_shin_push_raises_only_the_right_ankle_lift) {
  const SimRun run = run_standing(shipped_config(), {"R5:soft@1.0"}, kPush + kWindow);
  print_increments("R5:soft@1.0", run);
  const double ral = inc(run, "RAL");
  EXPECT_GT(ral, 30.0);
  for (const char* other : {"LAL", "LAR", "RAR", "LK", "RK", "LH", "RH", "LLR", "RLR", "WY"}) {
    EXPECT_GT(ral, 1.5 * inc(run, other)) << other;
  }
}

TEST(ThesisPatterns, r9_shoulder_push_raises_ankle_rolls_more_than_leg_rolls) {
  const SimRun run = run_standing(shipped_config(), {"R9:soft@1.0"}, kPush + kWindow);
  print_increments("R9:soft@1.0", run);
  const double lar = inc(run, "LAR"), rar = inc(run, "RAR");
  const double llr = inc(run, "LLR"), rlr = inc(run, "RLR");
  EXPECT_GT(std::min(lar, rar), std::max(llr, rlr));
  EXPECT_GT(lar + rar, 1.5 * (llr + rlr));
  // A coronal push leaves the sagittal ankle lifts far below the ankle rolls.
  EXPECT_GT(lar + rar, 2.0 * (inc(run, "LAL") + inc(run, "RAL")));
}

// R8 is ours (docs/sim.md): a pelvis push, with R1's pattern.
TEST(ThesisPatterns, r8_pelvis_push_has_the_chest_pattern_ankle_lift_then_knee_then_hip) {
  const SimRun run = run_standing(shipped_config(), {"R8:soft@1.0"}, kPush + kWindow);
  print_increments("R8:soft@1.0", run);
  for (const char* side : {"L", "R"}) {
    const std::string s(side);
    EXPECT_GT(inc(run, s + "AL"), inc(run, s + "K")) << side;
    EXPECT_GT(inc(run, s + "K"), inc(run, s + "H")) << side;
    EXPECT_GT(inc(run, s + "H"), 5.0 * inc(run, s + "LR")) << side;
  }
}

// The RC filter bounds how fast a push can be seen (docs/method.md §3): with a ten times smaller
// capacitor the ankle-lift counts reach half their rise much sooner.
TEST(ThesisPatterns, rc_filter_constant_sets_how_fast_a_push_shows_in_the_counts) {
  auto half_rise_ms = [](const SimConfig& cfg) {
    const SimRun run = run_standing(cfg, {"R1:soft@1.0"}, kPush + kWindow);
    const int ch = channel_of(cfg, "LAL");
    const double base = mean_counts(run, ch, kPush - 0.5, kPush);
    const double half = base + 0.5 * increment(run, ch, kPush, kWindow);
    for (int k = 1000; k < 1600; ++k) {
      if (run.counts[k][ch] >= half) return k - 1000;
    }
    return 1000;
  };
  SimConfig fast = shipped_config();
  fast.chain.filter_C_F = 4.7e-6;
  const int slow_ms = half_rise_ms(shipped_config());
  const int fast_ms = half_rise_ms(fast);
  std::printf("  LAL half rise after R1:soft: %d ms with 47 uF, %d ms with 4.7 uF\n", slow_ms,
              fast_ms);
  EXPECT_LT(fast_ms + 20, slow_ms);
}

// The thesis's magnitude signal (§13.2): the summed sagittal counts without the knees, and its
// change from one reading to the next ("Current_dif"), here readings 10 ms apart.
struct SagittalSum {
  double peak_rise = 0.0;  // over standing
  double max_dif = 0.0;
  int t_peak_ms = 0;
};

SagittalSum sagittal_sum(const SimRun& run) {
  const SimConfig& cfg = shipped_config();
  const int ch[4] = {channel_of(cfg, "LAL"), channel_of(cfg, "RAL"), channel_of(cfg, "LH"),
                     channel_of(cfg, "RH")};
  auto sum_at = [&](int k) {
    int s = 0;
    for (int c : ch) s += run.counts[k][c];
    return s;
  };
  double base = 0.0;
  for (int k = 500; k < 1000; ++k) base += sum_at(k) / 500.0;
  SagittalSum out;
  for (int k = 1000; k < 1000 + static_cast<int>(kWindow * 1000); k += 10) {
    if (sum_at(k) - base > out.peak_rise) {
      out.peak_rise = sum_at(k) - base;
      out.t_peak_ms = k - 1000;
    }
    out.max_dif = std::max(out.max_dif, static_cast<double>(sum_at(k) - sum_at(k - 10)));
  }
  return out;
}

TEST(ThesisPatterns, medium_chest_push_drives_summed_sagittal_counts_higher_and_faster_than_soft) {
  const SagittalSum soft = sagittal_sum(run_standing(shipped_config(), {"R1:soft@1.0"}, 1.6));
  const SimRun medium_run = run_standing(shipped_config(), {"R1:medium@1.0"}, 1.6);
  const SagittalSum medium = sagittal_sum(medium_run);
  std::printf(
      "  LAL+RAL+LH+RH over standing: soft peak %.0f (at %d ms), max 10 ms rise %.0f; "
      "medium peak %.0f (at %d ms), max 10 ms rise %.0f; medium max tilt %.1f deg\n",
      soft.peak_rise, soft.t_peak_ms, soft.max_dif, medium.peak_rise, medium.t_peak_ms,
      medium.max_dif, medium_run.truth.max_tilt_deg);
  EXPECT_GT(medium.peak_rise, 2.0 * soft.peak_rise);
  EXPECT_GT(medium.max_dif, 2.0 * soft.max_dif);
  EXPECT_FALSE(medium_run.truth.fallen) << "the medium preset is calibrated to be survivable";
}

}  // namespace
}  // namespace poise::sim::test
