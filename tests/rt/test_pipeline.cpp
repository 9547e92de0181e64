#include "rt/pipeline/pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "rt/alloc_counter.hpp"
#include "rt/config_error.hpp"
#include "rt/pipeline/safety_supervisor.hpp"

namespace poise::rt {
namespace {

constexpr int kJoints = 3;

// Test doubles behind the stage interfaces: each does what the test tells it to.
struct ScriptedIo final : RobotIo {
  SensorFrame next;
  JointCommand written;
  int writes = 0;
  void read(int64_t, SensorFrame& out) override { out = next; }
  void write(int64_t, const JointCommand& cmd) override {
    written = cmd;
    ++writes;
  }
};

struct ScriptedEstimator final : EstimatorStage {
  uint32_t flags = 0;
  bool onset = false;
  bool active = false;
  int8_t sagittal_dir = 0;
  void step(const SensorFrame&, const JointCommand&, int64_t t, Estimate& out) override {
    out = Estimate{};
    out.t_ns = t;
    out.flags = flags;
    out.push_onset = onset;
    out.push_active = active;
    out.sagittal_dir = sagittal_dir;
    out.region = PushRegion::kR1;
    out.magnitude = MagnitudeClass::kMedium;
  }
};

struct ScriptedPolicy final : PolicyStage {
  std::array<double, kMaxJoints> target{};
  void step(const Estimate&, const SensorFrame&, int64_t t, PolicyOutput& out) override {
    out.t_ns = t;
    out.n_joints = kJoints;
    out.q_target_rad = target;
  }
};

PipelineConfig config() {
  PipelineConfig c;
  c.rate_hz = 1000;
  c.limits.n_joints = kJoints;
  for (int j = 0; j < kJoints; ++j) {
    c.limits.q_min_rad[j] = -1.0;
    c.limits.q_max_rad[j] = 1.0;
    c.limits.v_max_radps[j] = 10.0;  // 0.01 rad a cycle at 1 kHz
  }
  c.safe_stance_rad = {0.1, 0.2, 0.3};
  c.safety.recover_hold_s = 0.01;  // 10 cycles
  return c;
}

struct Rig {
  ScriptedIo io;
  ScriptedEstimator est;
  ScriptedPolicy pol;
  Pipeline p;
  uint64_t k = 0;
  CycleRecord rec;
  Rig() { p.init(config(), io, est, pol, "test"); }
  void cycles(int n, bool overran = false) {
    for (int i = 0; i < n; ++i, ++k) {
      CycleInfo c;
      c.index = k;
      c.deadline_ns = static_cast<int64_t>(k + 1) * 1'000'000;
      c.period_ns = 1'000'000;
      p.step(c, overran, rec);
    }
  }
};

TEST(Pipeline, follows_the_policy_at_the_rate_limit) {
  Rig r;
  r.pol.target = {0.5, -0.5, 0.3};
  r.cycles(1);
  EXPECT_EQ(r.rec.safe_reasons, 0u);
  EXPECT_NEAR(r.io.written.q_rad[0], 0.5, 1e-12);  // first command: clamped only
  r.pol.target = {0.9, -0.5, 0.3};
  r.cycles(1);
  EXPECT_NEAR(r.io.written.q_rad[0], 0.51, 1e-12);  // 10 rad/s × 1 ms
  r.cycles(100);
  EXPECT_NEAR(r.io.written.q_rad[0], 0.9, 1e-12);
}

TEST(Pipeline, stale_input_commands_the_safe_stance_and_recovers_after_the_hold_time) {
  Rig r;
  r.pol.target = {0.5, 0.5, 0.5};
  r.cycles(200);
  r.est.flags = kEstCurrentStale;
  r.cycles(1);
  EXPECT_EQ(r.rec.safe_reasons, static_cast<uint32_t>(kSafeEstimateUnsafe));
  r.cycles(200);
  EXPECT_NEAR(r.io.written.q_rad[0], 0.1, 1e-12);
  EXPECT_NEAR(r.io.written.q_rad[2], 0.3, 1e-12);
  EXPECT_EQ(r.p.safety().entries(), 1u);
  r.est.flags = 0;
  r.cycles(5);
  EXPECT_NE(r.rec.safe_reasons, 0u);  // still holding: not 10 ms clear yet
  r.cycles(10);
  EXPECT_EQ(r.rec.safe_reasons, 0u);
}

TEST(Pipeline, non_finite_policy_target_and_repeated_overruns_are_safe_mode_reasons) {
  Rig r;
  r.pol.target = {0.0, std::numeric_limits<double>::quiet_NaN(), 0.0};
  r.cycles(1);
  EXPECT_TRUE(r.rec.safe_reasons & kSafePolicyNonFinite);
  for (int j = 0; j < kJoints; ++j) EXPECT_TRUE(std::isfinite(r.io.written.q_rad[j]));
  Rig r2;
  r2.cycles(4, true);
  EXPECT_EQ(r2.rec.safe_reasons, 0u);
  r2.cycles(1, true);
  EXPECT_TRUE(r2.rec.safe_reasons & kSafeOverruns);
}

TEST(Pipeline, driver_fault_is_recorded_with_its_time_and_holds_the_stance) {
  Rig r;
  r.pol.target = {0.7, 0.7, 0.7};
  r.cycles(3);
  r.io.next.fault = kDriverFaultSimUnstable;
  r.cycles(1);
  EXPECT_TRUE(r.rec.safe_reasons & kSafeDriverFault);
  EXPECT_EQ(r.p.driver_faults(), static_cast<uint32_t>(kDriverFaultSimUnstable));
  EXPECT_EQ(r.p.first_fault_ns(), 4'000'000);
}

// Whatever the policy asks (random, huge, NaN, infinite), every command is inside the joint
// range and within one rate step of the previous one.
TEST(SafetySupervisor, the_bit_table_names_every_reason_in_bit_order) {
  const std::vector<std::string> table = safe_reason_bit_names();
  ASSERT_GE(table.size(), 7u);  // kSafeEstimateUnsafe .. kSafeServoLimp at least
  for (std::size_t bit = 0; bit < table.size(); ++bit) {
    EXPECT_EQ(safe_reason_names(1u << bit), std::vector<std::string>{table[bit]}) << bit;
  }
  EXPECT_EQ(table[3], "fallen");
  EXPECT_TRUE(safe_reason_names(1u << table.size()).empty());  // the table ends at the last
}

TEST(OutputLimiter, never_leaves_joint_or_rate_limits_over_random_targets) {
  OutputLimiter lim;
  lim.init(config().limits, "test");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> wide(-50, 50);
  std::uniform_int_distribution<int> kind(0, 9);
  JointCommand cmd, prev;
  const double step = 10.0 * 0.001;
  for (int i = 0; i < 200'000; ++i) {
    std::array<double, kMaxJoints> t{};
    for (int j = 0; j < kJoints; ++j) {
      const int k = kind(rng);
      t[j] = k == 0 ? std::numeric_limits<double>::quiet_NaN()
             : k == 1 ? std::numeric_limits<double>::infinity()
                      : wide(rng);
    }
    lim.apply(t, 0.001, cmd);
    for (int j = 0; j < kJoints; ++j) {
      ASSERT_GE(cmd.q_rad[j], -1.0);
      ASSERT_LE(cmd.q_rad[j], 1.0);
      if (i > 0) {
        ASSERT_LE(std::abs(cmd.q_rad[j] - prev.q_rad[j]), step + 1e-15);
      }
    }
    prev = cmd;
  }
  EXPECT_GT(lim.stats().non_finite, 0u);
  EXPECT_GT(lim.stats().rate_clamps, 0u);
}

TEST(OutputLimiter, inconsistent_limits_are_a_config_error) {
  auto c = config();
  c.limits.q_min_rad[1] = 2.0;
  OutputLimiter lim;
  EXPECT_THROW(lim.init(c.limits, "robot.yaml"), ConfigError);
  c = config();
  c.limits.v_max_radps[0] = 0;
  EXPECT_THROW(lim.init(c.limits, "robot.yaml"), ConfigError);
}

}  // namespace
}  // namespace poise::rt
