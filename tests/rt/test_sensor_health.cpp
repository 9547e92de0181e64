// SensorHealth: frozen values that still arrive, a limp servo, non-finite joint feedback; no
// false verdict on noisy healthy frames or on a short unloading; no allocation in step().
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "drivers/sim/sim_rng.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/pipeline/sensor_health.hpp"

namespace {

using poise::SensorFrame;
using poise::rt::HealthChannels;
using poise::rt::HealthConfig;
using poise::rt::SensorHealth;

constexpr int kCh = 4;
constexpr int64_t kMs = 1'000'000;

HealthChannels channels() {
  HealthChannels c;
  c.n_channels = kCh;
  for (int k = 0; k < kCh; ++k) {
    c.idle_counts[k] = 2.0;
    c.counts_per_A[k] = 327.7;  // 10-bit ADC, 0.08 ohm, gain 20
    c.filter_tau_s[k] = 0.047;  // the thesis board's RC
  }
  c.partner = {1, 0, 3, 2};  // channels 0/1 and 2/3: the same joint in each leg
  for (int k = 0; k < kCh; ++k) {
    c.joint[k] = k;
    c.Nm_per_A[k] = 0.69;
  }
  return c;
}

// The robot model's gravity torque per joint: each servo carries 0.1 N·m (0.14 A over idle).
constexpr std::array<double, kCh> kModelTau{0.1, 0.1, 0.1, 0.1};
const std::span<const double> kModel(kModelTau.data(), kModelTau.size());

// A frame at cycle k that carries only currents (no joints, no IMU), its counts left to fill.
SensorFrame currents_only_frame(int64_t k) {
  SensorFrame f{};
  f.current.t_rx_ns = f.imu.t_rx_ns = k * kMs;
  f.current.seq = static_cast<uint32_t>(k);
  f.current.n_channels = kCh;
  f.current.flags = 0;
  f.joints.flags = f.imu.flags = poise::kSampleMissing;
  return f;
}

// A healthy frame at cycle k: counts around a standing load with half a count of noise, an
// IMU with noise, fresh time stamps.
struct Robot {
  poise::sim::SimRng rng{7};
  std::array<double, kCh> load{100, 100, 4, 4};
  void frame(int64_t k, SensorFrame& f) {
    f = SensorFrame{};
    f.current.t_rx_ns = k * kMs;
    f.current.seq = static_cast<uint32_t>(k);
    f.current.n_channels = kCh;
    f.current.flags = 0;
    for (int c = 0; c < kCh; ++c)
      f.current.counts[c] = static_cast<uint16_t>(std::lround(load[c] + 0.5 * rng.gaussian()));
    f.imu.t_rx_ns = k * kMs;
    f.imu.flags = 0;
    for (int a = 0; a < 3; ++a) {
      f.imu.gyro_radps[a] = 0.0066 * rng.gaussian();
      f.imu.accel_mps2[a] = (a == 2 ? 9.81 : 0.0) + 0.042 * rng.gaussian();
    }
    f.joints.flags = poise::kSampleMissing;
  }
};

// Runs `cycles` cycles of r from cycle k on (k advances), each first loaded by load(cycle since
// the start): the first cycle since the start at which a servo is limp, -1 when none is.
template <typename Load>
int64_t first_limp_cycle(SensorHealth& h, Robot& r, std::span<const double> model, int64_t& k,
                         int64_t cycles, Load load) {
  SensorFrame f, checked;
  const int64_t start = k;
  int64_t limp_at = -1;
  for (const int64_t end = start + cycles; k < end; ++k) {
    load(k - start);
    r.frame(k, f);
    if ((h.step(f, model, k * kMs, checked) & poise::rt::kHealthServoLimp) && limp_at < 0)
      limp_at = k - start;
  }
  return limp_at;
}
const auto kSameLoad = [](int64_t) {};

TEST(SensorHealth, healthy_noisy_frames_are_never_frozen) {
  SensorHealth h;
  h.init(HealthConfig{}, channels());
  Robot r;
  SensorFrame f, checked;
  for (int64_t k = 0; k < 20000; ++k) {
    r.frame(k, f);
    ASSERT_EQ(h.step(f, kModel, k * kMs, checked), 0u) << "cycle " << k;
    ASSERT_EQ(checked.current.flags, 0u);
  }
}

TEST(SensorHealth, stuck_counts_with_fresh_stamps_are_frozen_after_the_configured_frames) {
  HealthConfig cfg;
  SensorHealth h;
  h.init(cfg, channels());
  Robot r;
  SensorFrame f, checked, held;
  for (int64_t k = 0; k < 100; ++k) {
    r.frame(k, f);
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked), 0u);
    held = f;
  }
  int flagged_at = -1;
  for (int64_t k = 100; k < 150; ++k) {
    r.frame(k, f);
    f.current.counts = held.current.counts;  // stuck: the same counts, a new frame
    const uint32_t bits = h.step(f, kModel, k * kMs, checked);
    if ((bits & poise::rt::kHealthCurrentFrozen) && flagged_at < 0) {
      flagged_at = static_cast<int>(k - 100);
      EXPECT_NE(checked.current.flags & poise::kSampleStale, 0u);
      EXPECT_EQ(f.current.flags & poise::kSampleStale, 0u);  // the input itself is untouched
    }
  }
  EXPECT_EQ(flagged_at, cfg.current_frozen_frames - 1);
  // Fresh values again: no longer frozen.
  r.frame(150, f);
  EXPECT_EQ(h.step(f, kModel, 150 * kMs, checked) & poise::rt::kHealthCurrentFrozen, 0u);
}

TEST(SensorHealth, a_repeated_old_frame_is_not_counted_as_frozen) {
  // The same frame (same sequence number and stamp) read again is a stale board, which the age
  // check reports; it is not a new frame with old values.
  SensorHealth h;
  h.init(HealthConfig{}, channels());
  Robot r;
  SensorFrame f, checked;
  r.frame(0, f);
  for (int64_t k = 0; k < 100; ++k)
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthCurrentFrozen, 0u);
}

TEST(SensorHealth, frozen_imu_is_flagged_and_nan_is_left_to_the_corrupt_check) {
  HealthConfig cfg;
  SensorHealth h;
  h.init(cfg, channels());
  Robot r;
  SensorFrame f, checked, held;
  for (int64_t k = 0; k < 50; ++k) {
    r.frame(k, f);
    h.step(f, kModel, k * kMs, checked);
    held = f;
  }
  uint32_t bits = 0;
  for (int64_t k = 50; k < 50 + cfg.imu_frozen_samples; ++k) {
    r.frame(k, f);
    f.imu.gyro_radps = held.imu.gyro_radps;
    f.imu.accel_mps2 = held.imu.accel_mps2;
    bits = h.step(f, kModel, k * kMs, checked);
  }
  EXPECT_NE(bits & poise::rt::kHealthImuFrozen, 0u);
  EXPECT_NE(checked.imu.flags & poise::kSampleStale, 0u);

  h.init(cfg, channels());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int64_t k = 0; k < 50; ++k) {
    r.frame(k, f);
    if (k >= 20) f.imu.gyro_radps = {nan, nan, nan};
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthImuFrozen, 0u);
  }
}

TEST(SensorHealth, non_finite_joint_feedback_is_flagged_corrupt_for_the_estimator) {
  SensorHealth h;
  h.init(HealthConfig{}, channels());
  Robot r;
  SensorFrame f, checked;
  r.frame(0, f);
  f.joints.flags = 0;
  f.joints.n_joints = 3;
  f.joints.q_rad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(h.step(f, kModel, 0, checked) & poise::rt::kHealthJointsNonFinite, 0u);
  EXPECT_NE(checked.joints.flags & poise::kSampleCorrupt, 0u);
}

TEST(SensorHealth, a_loaded_channel_at_idle_while_its_partner_loads_up_is_limp) {
  HealthConfig cfg;
  SensorHealth h;
  h.init(cfg, channels());
  Robot r;
  SensorFrame f, checked;
  const int64_t learn = static_cast<int64_t>(cfg.limp_learn_s * 1000) + 10;
  for (int64_t k = 0; k < learn; ++k) {
    r.frame(k, f);
    ASSERT_EQ(h.step(f, kModel, k * kMs, checked), 0u);
  }
  // Channel 0 goes to idle, channel 1 (its partner) takes the load.
  r.load = {2, 200, 4, 4};
  int64_t k = learn;
  const int64_t limp_at = first_limp_cycle(
      h, r, kModel, k, static_cast<int64_t>(cfg.limp_hold_s * 1000) + 200, kSameLoad);
  EXPECT_EQ(h.limp_channel(), 0);
  // The load moves here in one frame, which no current through the board's input filter can do:
  // the noise test holds the frames out while the jump is in its window (noise_window + 1
  // frames), and the hold time runs from there.
  EXPECT_NEAR(static_cast<double>(limp_at), cfg.limp_hold_s * 1000 + cfg.noise_window + 1, 2);
}

TEST(SensorHealth, a_short_unloading_or_an_unloaded_partner_is_not_limp) {
  HealthConfig cfg;
  SensorHealth h;
  h.init(cfg, channels());
  Robot r;
  SensorFrame f, checked;
  int64_t k = 0;
  for (; k < 1100; ++k) {
    r.frame(k, f);
    h.step(f, kModel, k * kMs, checked);
  }
  // A push unloads channel 0 onto channel 1 for less than the hold time.
  r.load = {2, 200, 4, 4};
  for (int64_t end = k + static_cast<int64_t>(cfg.limp_hold_s * 1000) - 20; k < end; ++k) {
    r.frame(k, f);
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthServoLimp, 0u);
  }
  // Standing again, long enough to end the spell.
  r.load = {100, 100, 4, 4};
  for (int64_t end = k + 200; k < end; ++k) {
    r.frame(k, f);
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthServoLimp, 0u);
  }
  // Channel 0 at idle for long, but nothing took its load (the robot sat down, say): not limp.
  r.load = {2, 100, 4, 4};
  for (int64_t end = k + 1000; k < end; ++k) {
    r.frame(k, f);
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthServoLimp, 0u);
  }
  // Channels 2 and 3 never carried load: they are not judged at all.
  r.load = {100, 100, 2, 200};
  for (int64_t end = k + 1000; k < end; ++k) {
    r.frame(k, f);
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthServoLimp, 0u);
  }
}

// A push can leave a healthy servo at idle with its partner loaded for up to 0.41 s
// (docs/faults.md); a limp one stays there. Without the model's torque, or where the model says
// the joint carries nothing, idle is what a healthy servo draws, and nothing is judged.
TEST(SensorHealth, no_verdict_without_the_model_or_where_it_says_the_joint_carries_nothing) {
  HealthConfig cfg;
  for (int variant = 0; variant < 2; ++variant) {
    SensorHealth h;
    h.init(cfg, channels());
    Robot r;
    SensorFrame f, checked;
    std::array<double, kCh> tau = kModelTau;
    tau[0] = 0.01;  // 0.014 A: below limp_model_load_A
    const std::span<const double> model =
        variant == 0 ? std::span<const double>() : std::span<const double>(tau.data(), kCh);
    int64_t k = 0;
    for (; k < 1100; ++k) {
      r.frame(k, f);
      ASSERT_EQ(h.step(f, model, k * kMs, checked), 0u);
    }
    r.load = {2, 200, 4, 4};
    for (int64_t end = k + 2000; k < end; ++k) {
      r.frame(k, f);
      EXPECT_EQ(h.step(f, model, k * kMs, checked) & poise::rt::kHealthServoLimp, 0u)
          << (variant == 0 ? "no model" : "the model says it carries nothing") << ", cycle " << k;
    }
  }
}

// A break of limp_gap_s or less (a frame of noise above the margin) does not start the hold
// again; a longer one does.
TEST(SensorHealth, a_short_break_keeps_the_limp_spell_a_longer_one_starts_it_again) {
  HealthConfig cfg;
  const auto hold = static_cast<int64_t>(cfg.limp_hold_s * 1000);
  const auto gap = static_cast<int64_t>(cfg.limp_gap_s * 1000);
  for (const int64_t brk : {gap - 5, gap + 20}) {
    SensorHealth h;
    h.init(cfg, channels());
    Robot r;
    SensorFrame f, checked;
    int64_t k = 0;
    for (; k < 1100; ++k) {
      r.frame(k, f);
      h.step(f, kModel, k * kMs, checked);
    }
    // Down to idle in steps the noise test does not mind (a filtered fall), onto the partner.
    for (int i = 0; i < 93; ++i, ++k) {  // to 8 counts: 6 over idle, not yet at idle
      r.load = {100.0 - i, 102.0 + i, 4, 4};
      r.frame(k, f);
      ASSERT_EQ(h.step(f, kModel, k * kMs, checked), 0u) << "cycle " << k;
    }
    r.load = {2, 200, 4, 4};
    // 8 counts over idle (beyond limp_idle_margin_A's 4) for brk frames, 100 ms in.
    const int64_t limp_at = first_limp_cycle(h, r, kModel, k, 2 * hold, [&](int64_t i) {
      r.load[0] = (i >= 100 && i < 100 + brk) ? 10 : 2;
    });
    const int64_t expected = brk <= gap ? hold : 100 + brk + hold;
    EXPECT_NEAR(static_cast<double>(limp_at), static_cast<double>(expected), 3) << "break " << brk;
  }
}

// The body's sway after a push moves the load off the partner for a while, never off a limp
// servo: the partner loaded in limp_partner_share of the spell is enough, less is not.
TEST(SensorHealth, the_partner_need_carry_the_load_in_only_a_share_of_the_spell) {
  HealthConfig cfg;
  const auto hold = static_cast<int64_t>(cfg.limp_hold_s * 1000);
  for (const double share : {0.7, 0.3}) {
    SensorHealth h;
    h.init(cfg, channels());
    Robot r;
    SensorFrame f, checked;
    int64_t k = 0;
    for (; k < 1100; ++k) {
      r.frame(k, f);
      h.step(f, kModel, k * kMs, checked);
    }
    for (int i = 0; i < 93; ++i, ++k) {  // down to 8 counts, onto the partner, gently
      r.load = {100.0 - i, 102.0 + i, 4, 4};
      r.frame(k, f);
      h.step(f, kModel, k * kMs, checked);
    }
    const auto loaded = static_cast<int64_t>(share * static_cast<double>(hold));
    // At idle from here on; the partner loaded for the first `loaded` frames, then not.
    const int64_t limp_at = first_limp_cycle(h, r, kModel, k, 3 * hold, [&](int64_t i) {
      r.load = {2, i < loaded ? 200.0 : 100.0, 4, 4};
    });
    if (share >= cfg.limp_partner_share) {
      EXPECT_NEAR(static_cast<double>(limp_at), static_cast<double>(hold), 3) << "share " << share;
    } else {
      EXPECT_EQ(limp_at, -1) << "share " << share;
    }
  }
}

// Two legs of a hip and a knee each, as the robot's: channels 0/1 the hips, 2/3 the knees
// (legs 0, 1), standing at 0.3 A and 0.9 A over idle. In the pose that counters a chest push
// the model asks almost nothing of the hips (0.01 N·m, 0.014 A: under limp_model_load_A)
// while the foot still bears the body's weight (docs/faults.md, the limp hip after a push).
HealthChannels legs() {
  HealthChannels c = channels();
  c.leg = HealthChannels::no_leg();
  c.leg[0] = c.leg[2] = 0;
  c.leg[1] = c.leg[3] = 1;
  return c;
}
constexpr std::array<double, kCh> kCounterTau{0.01, 0.01, 0.5, 0.5};
const std::span<const double> kCounter(kCounterTau.data(), kCounterTau.size());
constexpr std::array<double, kCh> kLegsStanding{100, 100, 300, 300};

// Learns the standing draw, then brings the left hip down to `hip` counts and the right hip up
// to 200 in steps its input filter could pass (no noise verdict), with the left knee at `knee`.
// Returns the cycle after the fall.
int64_t learn_and_unload_left_hip(SensorHealth& h, Robot& r, double hip, double knee) {
  SensorFrame f, checked;
  r.load = {kLegsStanding[0], kLegsStanding[1], kLegsStanding[2], kLegsStanding[3]};
  int64_t k = 0;
  for (; k < 1100; ++k) {
    r.frame(k, f);
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked), 0u) << "cycle " << k;
  }
  for (int i = 0; i < 100; ++i, ++k) {
    const double a = (i + 1) / 100.0;
    r.load = {100 + a * (hip - 100), 100 + a * 100, 300 + a * (knee - 300), 300};
    r.frame(k, f);
    EXPECT_EQ(h.step(f, kCounter, k * kMs, checked), 0u) << "cycle " << k;
  }
  return k;
}

// A limp hip where the model's torque on it is small but its foot bears weight (the knee
// beside it draws its share) and the partner carries the load: limp after the hold; a knee
// drawing less than limp_leg_load_share of its standing load does not count.
TEST(SensorHealth, a_limp_hip_in_a_countering_pose_is_limp_where_its_leg_bears_weight) {
  HealthConfig cfg;
  const auto hold = static_cast<int64_t>(cfg.limp_hold_s * 1000);
  for (const double knee_share : {0.9, 0.6, 0.4}) {
    SensorHealth h;
    h.init(cfg, legs());
    Robot r;
    const double knee = 2 + knee_share * (kLegsStanding[2] - 2);
    int64_t k = learn_and_unload_left_hip(h, r, 2, knee);
    SensorFrame f, checked;
    const int64_t limp_at = first_limp_cycle(h, r, kCounter, k, 3 * hold, kSameLoad);
    if (knee_share >= cfg.limp_leg_load_share) {
      // At idle (4 counts over it, the margin) from about 2 frames before the fall's end.
      EXPECT_NEAR(static_cast<double>(limp_at), static_cast<double>(hold), 4) << knee_share;
      EXPECT_EQ(h.limp_channel(), 0) << knee_share;
    } else {
      EXPECT_EQ(limp_at, -1) << "knee at " << knee_share << " of its standing draw";
    }
  }
}

// Under the same loads and the same small model torque: a healthy hip in the countering pose
// draws over idle (the push's force and the legs' squeeze on it), a hip whose leg is off the
// floor (its knee near idle too) carries nothing, and a spell shorter than the hold is a push's,
// the longest measured one included. None is limp.
TEST(SensorHealth, a_healthy_hip_under_the_same_loads_is_never_limp) {
  HealthConfig cfg;
  const auto hold = static_cast<int64_t>(cfg.limp_hold_s * 1000);
  struct Case {
    const char* what;
    double hip, knee;
    int64_t frames;  // how long it stays so
  };
  for (const Case& c : {Case{"loaded hip, 0.05 A over idle", 2 + 0.05 * 327.7, 280, 3000},
                        Case{"leg off the floor", 2, 30, 3000},
                        Case{"an unloading shorter than the hold", 2, 280, hold - 20},
                        // The longest a healthy push has been seen to leave a servo at idle
                        // with its partner loaded (0.627 s, fast board; docs/faults.md).
                        Case{"the longest healthy unloading measured", 2, 280, 640}}) {
    SensorHealth h;
    h.init(cfg, legs());
    Robot r;
    int64_t k = learn_and_unload_left_hip(h, r, c.hip, c.knee);
    SensorFrame f, checked;
    for (int64_t end = k + c.frames; k < end; ++k) {
      r.frame(k, f);
      ASSERT_EQ(h.step(f, kCounter, k * kMs, checked) & poise::rt::kHealthServoLimp, 0u)
          << c.what << ", cycle " << k;
    }
    // Standing again.
    for (int i = 0; i < 100; ++i, ++k) {
      const double a = (i + 1) / 100.0;
      r.load = {c.hip + a * (100 - c.hip), 200 - a * 100, c.knee + a * (300 - c.knee), 300};
      r.frame(k, f);
      ASSERT_EQ(h.step(f, kCounter, k * kMs, checked), 0u) << c.what << ", cycle " << k;
    }
    for (int64_t end = k + 1000; k < end; ++k) {
      r.frame(k, f);
      ASSERT_EQ(h.step(f, kCounter, k * kMs, checked), 0u) << c.what << ", cycle " << k;
    }
  }
}

// A push can leave a healthy hip at idle, its foot down and its partner loaded in every frame,
// but having handed the partner little (0.2 of its standing draw on average where the leg's
// rule admitted the longest such healthy spell, docs/faults.md); a limp hip's load is on its
// partner (0.97 times its standing draw and more). Below limp_partner_take: not limp.
TEST(SensorHealth, a_partner_that_took_less_than_the_servos_standing_load_does_not_make_it_limp) {
  HealthConfig cfg;
  const auto hold = static_cast<int64_t>(cfg.limp_hold_s * 1000);
  for (const double take : {0.7, 0.3}) {
    SensorHealth h;
    h.init(cfg, legs());
    Robot r;
    int64_t k = learn_and_unload_left_hip(h, r, 2, 280);
    SensorFrame f, checked;
    // The right hip over its standing draw by `take` of the left hip's (98 counts over idle),
    // at least limp_partner_rise_A (10 counts) in every frame. Brought there gently.
    const double partner = 100 + take * 98;
    for (int i = 0; i < 20; ++i, ++k) {
      r.load[1] = 200 + (i + 1) / 20.0 * (partner - 200);
      r.frame(k, f);
      h.step(f, kCounter, k * kMs, checked);
    }
    const int64_t limp_at = first_limp_cycle(h, r, kCounter, k, 3 * hold, kSameLoad);
    if (take >= cfg.limp_partner_take) {
      EXPECT_GE(limp_at, 0) << "take " << take;
      EXPECT_LE(limp_at, hold) << "take " << take;  // the spell began before the partner eased
    } else {
      EXPECT_EQ(limp_at, -1) << "take " << take;
    }
  }
}

TEST(SensorHealth, a_current_noise_burst_is_noisy_within_three_frames_and_clears_after_it) {
  HealthConfig cfg;
  SensorHealth h;
  h.init(cfg, channels());
  Robot r;
  poise::sim::SimRng burst(11);
  SensorFrame f, checked;
  for (int64_t k = 0; k < 200; ++k) {
    r.frame(k, f);
    ASSERT_EQ(h.step(f, kModel, k * kMs, checked), 0u);
  }
  EXPECT_LT(h.current_noise_peak(), 0.35);  // half a count of ADC noise: far below the bound
  int first = -1, last = -1;
  for (int64_t k = 200; k < 500; ++k) {
    r.frame(k, f);
    if (k < 300) {  // a burst of sigma 20 counts on every channel, as FaultyRobot adds it
      for (int c = 0; c < kCh; ++c)
        f.current.counts[c] = static_cast<uint16_t>(
            std::clamp<long>(std::lround(f.current.counts[c] + 20.0 * burst.gaussian()), 0, 1023));
    }
    const uint32_t bits = h.step(f, kModel, k * kMs, checked);
    EXPECT_EQ(bits & poise::rt::kHealthImuNoisy, 0u);
    if (bits & poise::rt::kHealthCurrentNoisy) {
      if (first < 0) first = static_cast<int>(k);
      last = static_cast<int>(k);
      EXPECT_NE(checked.current.flags & poise::kSampleCorrupt, 0u);
    } else if (k >= 200 && k < 300 && first >= 0) {
      ADD_FAILURE() << "the burst went unseen at cycle " << k;
    }
  }
  EXPECT_GE(first, 200);
  EXPECT_LE(first, 202);
  // Clean frames again: the window empties of the burst within noise_window frames.
  EXPECT_GE(last, 299);
  EXPECT_LE(last, 299 + cfg.noise_window);
}

// The fast board (config/sim/tigerbot_fastboard_sim.yaml): 14-bit sums of 16 conversions,
// 16 x the thesis board's counts per ampere, and a 1 ms RC that passes a servo's step of load
// almost whole into the next frame.
HealthChannels fast_board_channels() {
  HealthChannels c = channels();
  for (int k = 0; k < kCh; ++k) {
    c.idle_counts[k] = 2.0 * 16;
    c.counts_per_A[k] = 16 * 327.7;
    c.filter_tau_s[k] = 0.001;
  }
  c.max_counts = 16 * 1023;
  return c;
}

// The servos' loads stepping as in a hard push (each channel by up to an ampere, every few
// frames, on every channel at once), seen through a board's RC: on neither board is it noise.
// The bound in the thesis board's counts called the fast board's frames noisy, since its RC
// lets the steps through (16 counts against its 0.6 x 1 A x 16 x 327.7).
TEST(SensorHealth, the_servos_load_steps_through_either_boards_filter_are_not_noise) {
  for (const bool fast : {false, true}) {
    const HealthChannels ch = fast ? fast_board_channels() : channels();
    SensorHealth h;
    h.init(HealthConfig{}, ch);
    poise::sim::SimRng rng(3);
    std::array<double, kCh> load_A{0.3, 0.3, 0.3, 0.3}, filtered_A = load_A;
    const double pass = 1 - std::exp(-1e-3 / ch.filter_tau_s[0]);
    const double adc_sigma = fast ? 2.0 : 0.5;  // counts: 16 conversions of half a count each
    SensorFrame f, checked;
    for (int64_t k = 0; k < 4000; ++k) {
      f = currents_only_frame(k);
      if (k % 3 == 0) {
        for (double& l : load_A) l = std::clamp(l + 0.5 * rng.gaussian(), 0.05, 1.5);
      }
      for (int c = 0; c < kCh; ++c) {
        filtered_A[c] += (load_A[c] - filtered_A[c]) * pass;
        f.current.counts[c] = static_cast<uint16_t>(
            std::lround(filtered_A[c] * ch.counts_per_A[c] + adc_sigma * rng.gaussian()));
      }
      ASSERT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthCurrentNoisy, 0u)
          << (fast ? "fast" : "thesis") << " board, cycle " << k;
    }
    EXPECT_GT(h.current_noise_peak(), 0.1) << "the steps must load the test";
  }
}

// A burst of noise after the fast board's filter: sigma 0.8 A (4200 counts), what the board can
// tell from its servos' own steps (docs/faults.md), is noisy within noise_window frames.
TEST(SensorHealth, a_noise_burst_on_the_fast_board_is_noisy_within_the_window) {
  HealthConfig cfg;
  SensorHealth h;
  const HealthChannels ch = fast_board_channels();
  h.init(cfg, ch);
  poise::sim::SimRng rng(9), burst(13);
  SensorFrame f, checked;
  int first = -1;
  for (int64_t k = 0; k < 400; ++k) {
    f = currents_only_frame(k);
    for (int c = 0; c < kCh; ++c) {
      double v = 1.5 * ch.counts_per_A[c] + 2.0 * rng.gaussian();
      if (k >= 200) v += 0.8 * ch.counts_per_A[c] * burst.gaussian();
      f.current.counts[c] = static_cast<uint16_t>(std::clamp<long>(std::lround(v), 0, ch.max_counts));
    }
    const uint32_t bits = h.step(f, kModel, k * kMs, checked);
    if (k < 200) {
      ASSERT_EQ(bits, 0u) << "cycle " << k;
    }
    if ((bits & poise::rt::kHealthCurrentNoisy) && first < 0) first = static_cast<int>(k);
  }
  EXPECT_GE(first, 200);
  EXPECT_LE(first, 200 + cfg.noise_window);
}

// The fast board's frames under a hard push's load steps (as above) on every channel, with a
// burst of sigma_A from frame `burst_from` on: the first noisy frame, -1: none. Before the burst
// no frame may be noisy.
int fast_board_burst_found_at(double sigma_A, int64_t burst_from, uint64_t seed,
                              double* sigma_peak = nullptr) {
  const HealthChannels ch = fast_board_channels();
  HealthConfig cfg;
  SensorHealth h;
  h.init(cfg, ch);
  poise::sim::SimRng rng(seed), burst(seed + 100);
  std::array<double, kCh> load_A{0.3, 0.3, 0.3, 0.3}, filtered_A = load_A;
  const double pass = 1 - std::exp(-1e-3 / ch.filter_tau_s[0]);
  SensorFrame f, checked;
  for (int64_t k = 0; k < burst_from + 100; ++k) {
    f = currents_only_frame(k);
    if (k % 3 == 0) {
      for (double& l : load_A) l = std::clamp(l + 0.5 * rng.gaussian(), 0.05, 1.5);
    }
    for (int c = 0; c < kCh; ++c) {
      filtered_A[c] += (load_A[c] - filtered_A[c]) * pass;
      double v = filtered_A[c] * ch.counts_per_A[c] + 2.0 * rng.gaussian();
      if (k >= burst_from) v += sigma_A * ch.counts_per_A[c] * burst.gaussian();  // FaultyRobot's
      f.current.counts[c] = static_cast<uint16_t>(std::clamp<long>(std::lround(v), 0, ch.max_counts));
    }
    const uint32_t bits = h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthCurrentNoisy;
    if (k < burst_from) {
      EXPECT_EQ(bits, 0u) << "a false verdict at cycle " << k;
      if (sigma_peak != nullptr) *sigma_peak = h.current_noise_sigma_peak();
    } else if (bits != 0) {
      return static_cast<int>(k - burst_from);
    }
  }
  return -1;
}

// A burst far smaller than the servos' own load steps, which the second differences cannot
// tell from them on the fast board (sigma 0.1 A is 0.39 A of second difference over the 63 %
// share, against its 2 A bound), is told by how its first differences cancel: found within the
// current board's max_age (30 ms) plus two cycles, on every seed, while the steps alone stay
// far below current_noise_sigma_A.
TEST(SensorHealth, a_small_burst_on_the_fast_board_is_found_by_how_its_differences_cancel) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    double healthy_peak = 0;
    const int found = fast_board_burst_found_at(0.1, 1000, seed, &healthy_peak);
    EXPECT_GE(found, 0) << "seed " << seed;
    EXPECT_LE(found, 32) << "seed " << seed;
    EXPECT_LT(healthy_peak, 0.5) << "seed " << seed;
  }
}

// Half the channels whose load alternates frame to frame (servos chattering in a hard push,
// which the fast board's filter passes): their differences cancel as noise's do, but on half
// the board's channels, not every one, so the lower quartile over the channels leaves them out.
TEST(SensorHealth, half_the_channels_alternating_frame_to_frame_are_not_noise) {
  const HealthChannels ch = fast_board_channels();
  SensorHealth h;
  h.init(HealthConfig{}, ch);
  poise::sim::SimRng rng(5);
  SensorFrame f, checked;
  for (int64_t k = 0; k < 1000; ++k) {
    f = currents_only_frame(k);
    for (int c = 0; c < kCh; ++c) {
      double v_A = 0.5;
      if (c == 1 || c == 2) v_A += (k % 2 == 0 ? 0.2 : -0.2);
      f.current.counts[c] = static_cast<uint16_t>(
          std::lround(v_A * ch.counts_per_A[c] + 2.0 * rng.gaussian()));
    }
    ASSERT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthCurrentNoisy, 0u)
        << "cycle " << k;
  }
}

TEST(SensorHealth, an_imu_noise_burst_is_noisy_and_a_smooth_push_like_swing_is_not) {
  HealthConfig cfg;
  SensorHealth h;
  h.init(cfg, channels());
  Robot r;
  poise::sim::SimRng burst(5);
  SensorFrame f, checked;
  // A push as the filtered sensors show it: a 0.1 s half-sine of 2 rad/s on the gyro, 4 m/s^2 on
  // the accelerometer and 300 counts on the current channels, each through its low-pass.
  double g = 0, a = 0, cur = 0;
  for (int64_t k = 0; k < 1000; ++k) {
    r.frame(k, f);
    const double t = static_cast<double>(k - 300) * 1e-3;
    const double in = (t >= 0 && t < 0.1) ? std::sin(M_PI * t / 0.1) : 0.0;
    g += (2.0 * in - g) * (1 - std::exp(-2 * M_PI * 98 * 1e-3));
    a += (4.0 * in - a) * (1 - std::exp(-2 * M_PI * 50 * 1e-3));
    cur += (300.0 * in - cur) * (1 - std::exp(-1e-3 / 0.047));
    f.imu.gyro_radps[1] += g;
    f.imu.accel_mps2[0] += a;
    for (int c = 0; c < kCh; ++c) f.current.counts[c] = static_cast<uint16_t>(f.current.counts[c] + std::lround(cur));
    ASSERT_EQ(h.step(f, kModel, k * kMs, checked), 0u) << "cycle " << k;
  }
  int first = -1;
  for (int64_t k = 1000; k < 1100; ++k) {
    r.frame(k, f);
    for (int i = 0; i < 3; ++i) {
      f.imu.gyro_radps[i] += 0.5 * burst.gaussian();
      f.imu.accel_mps2[i] += 0.5 * burst.gaussian();
    }
    const uint32_t bits = h.step(f, kModel, k * kMs, checked);
    EXPECT_EQ(bits & poise::rt::kHealthCurrentNoisy, 0u);
    if ((bits & poise::rt::kHealthImuNoisy) && first < 0) {
      first = static_cast<int>(k - 1000);
      EXPECT_NE(checked.imu.flags & poise::kSampleCorrupt, 0u);
    }
  }
  EXPECT_GE(first, 0);
  EXPECT_LE(first, 3);
}

TEST(SensorHealth, a_channel_jumping_to_full_scale_is_not_noise) {
  SensorHealth h;
  h.init(HealthConfig{}, channels());
  Robot r;
  SensorFrame f, checked;
  for (int64_t k = 0; k < 400; ++k) {
    r.frame(k, f);
    if ((k / 5) % 2 == 1) f.current.counts[0] = 1023;  // saturated, then back, every 5 frames
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthCurrentNoisy, 0u) << "cycle " << k;
  }
}

TEST(SensorHealth, a_stalled_loop_or_a_frozen_spell_in_a_moving_signal_is_not_noise) {
  SensorHealth h;
  h.init(HealthConfig{}, channels());
  Robot r;
  SensorFrame f, checked, held;
  // Every channel rising two counts a millisecond (a push through the input filter); the loop
  // stalls for 30 ms at cycle 200 (the frame after it is 60 counts on), and the counts freeze
  // for 20 frames at cycle 380 and then catch up at once.
  auto at = [&](int64_t k) {
    r.frame(k, f);
    for (int c = 0; c < kCh; ++c) f.current.counts[c] = static_cast<uint16_t>(f.current.counts[c] + 2 * k);
  };
  for (int64_t k = 0; k < 440; ++k) {
    if (k >= 200 && k < 230) continue;
    at(k);
    if (k == 380) held = f;
    if (k > 380 && k < 400) f.current.counts = held.current.counts;
    EXPECT_EQ(h.step(f, kModel, k * kMs, checked) & poise::rt::kHealthCurrentNoisy, 0u) << "cycle " << k;
  }
}

TEST(SensorHealth, step_does_not_allocate) {
  SensorHealth h;
  h.init(HealthConfig{}, channels());
  Robot r;
  SensorFrame f, checked;
  poise::rt::AllocScope scope;
  for (int64_t k = 0; k < 3000; ++k) {
    r.frame(k, f);
    if (k > 1500) f.current.counts[0] = 2;
    h.step(f, kModel, k * kMs, checked);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
