// No command outside the joint limits or faster than the rate limit, whatever the estimator
// says: 10^6 random estimates per controller, with NaN, infinities, huge values, random flags
// and random (also backwards and very long) cycle gaps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "policy_fixture.hpp"

namespace poise::policy {
namespace {

double wild(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 19);
  std::uniform_real_distribution<double> u(-1, 1);
  switch (kind(rng)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return 1e300 * u(rng);
    case 4:
      return 0.0;
    case 5:
    case 6:
      return 5000 * u(rng);
    default:
      return 3 * u(rng);
  }
}

Estimate random_estimate(std::mt19937_64& rng) {
  Estimate e;
  std::uniform_int_distribution<uint32_t> bits(0, 511);
  std::uniform_int_distribution<int> small(-1, 1), region(0, 10), coin(0, 9);
  e.flags = coin(rng) < 8 ? 0u : bits(rng);
  e.sagittal_Nm = wild(rng), e.coronal_Nm = wild(rng);
  e.sagittal_rate_Nmps = wild(rng), e.coronal_rate_Nmps = wild(rng);
  e.sagittal_counts = wild(rng), e.sagittal_counts_dif = wild(rng);
  e.coronal_counts = wild(rng), e.coronal_counts_dif = wild(rng);
  e.sagittal_dir = static_cast<int8_t>(small(rng));
  e.coronal_dir = static_cast<int8_t>(small(rng));
  e.pitch_rate_radps = wild(rng), e.roll_rate_radps = wild(rng);
  e.tilt_pitch_rad = wild(rng), e.tilt_roll_rad = wild(rng);
  e.region = static_cast<PushRegion>(region(rng));
  e.push_Nm = wild(rng);
  return e;
}

TEST(LimitsProperty, million_random_estimates_never_leave_joint_or_rate_limits) {
  const auto& s = test::setup();
  const auto& pj = s.joints;
  constexpr int kCycles = 1'000'000;
  for (const auto& name : controller_names()) {
    auto ctl = make_controller(name, pj, s.table, s.cfg, &*s.robot);
    std::mt19937_64 rng(0x5eed + name.size());
    std::uniform_int_distribution<int64_t> gap(-2'000'000, 12'000'000);
    std::uniform_int_distribution<int> coin(0, 999);
    SensorFrame in{};
    PolicyOutput o{};
    JointVec prev = pj.standing_rad;
    int64_t t = 0, t_max = 0;
    int64_t violations = 0;
    for (int k = 0; k < kCycles; ++k) {
      // Mostly 200 Hz; sometimes backwards, sometimes a 1 s stall.
      t += coin(rng) == 0 ? 1'000'000'000 : gap(rng);
      ctl->step(random_estimate(rng), in, t, o);
      const double dt =
          t > t_max ? std::min(static_cast<double>(t - t_max) * 1e-9, s.cfg.limits.max_dt_s) : 0.0;
      t_max = std::max(t, t_max);
      for (int i = 0; i < pj.nq; ++i) {
        const double q = o.q_target_rad[i];
        const double vmax = std::min(s.cfg.limits.servo_speed_radps, pj.velocity_radps[i]);
        const bool ok = std::isfinite(q) && q >= pj.lower_rad[i] && q <= pj.upper_rad[i] &&
                        std::abs(q - prev[i]) <= vmax * dt + 1e-12;
        if (!ok && violations++ < 5)
          ADD_FAILURE() << name << " cycle " << k << " " << pj.names[i] << " q=" << q
                        << " prev=" << prev[i] << " dt=" << dt;
      }
      prev = o.q_target_rad;
    }
    EXPECT_EQ(violations, 0) << name;
  }
}

}  // namespace
}  // namespace poise::policy
