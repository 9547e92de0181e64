#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "estimators/push/imu_only_detector.hpp"
#include "rt/alloc_counter.hpp"

namespace poise::est {
namespace {

const std::string kYaml =
    std::string(POISE_SOURCE_DIR) + "/config/estimators/tigerbot_estimator.yaml";
constexpr int64_t kMs = 1'000'000;

SensorFrame imu_frame(int64_t t_ns, double pitch_rate, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 0.005);
  SensorFrame f;
  f.imu.flags = 0;
  f.imu.t_rx_ns = t_ns;
  f.imu.gyro_radps = {0.01 + n(rng), 0.02 + pitch_rate + n(rng), n(rng)};  // with a bias
  f.imu.accel_mps2 = {n(rng), n(rng), 9.81 + n(rng)};
  return f;
}

TEST(ImuOnlyDetector, detects_a_pitch_rate_push_after_its_sample_count_not_noise) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  ImuOnlyDetector det;
  det.init(cfg);
  std::mt19937 rng(4);
  Estimate e;
  JointCommand cmd;
  int64_t t = 0;
  for (; t < 3000 * kMs; t += kMs) {
    det.step(imu_frame(t, 0.0, rng), cmd, t, e);
    ASSERT_FALSE(e.push_onset) << "false alarm at " << t;
  }
  EXPECT_EQ(e.flags & kEstBaselineLearning, 0u);
  EXPECT_LT(det.quiet_peak_ratio(), 0.5);
  int onset_at = -1;
  for (int k = 0; k < 100; ++k, t += kMs) {
    det.step(imu_frame(t, -0.5, rng), cmd, t, e);  // falling backwards
    if (e.push_onset) {
      onset_at = k;
      EXPECT_EQ(e.sagittal_dir, -1);
    }
  }
  EXPECT_EQ(onset_at, cfg.imu_samples - 1);
  EXPECT_TRUE(e.push_active);
}

// The IMU board turned by 90 degrees about z in the imu link (v_link = Rz(90) v_board): the
// board's x axis measures the link's pitch rate. With the calibrated mounting (the robot model's
// R_IS, in cfg.R_IS) the push is sagittal, as on a board mounted straight.
TEST(ImuOnlyDetector, a_board_mounted_turned_sees_the_push_in_the_link_frame_once_calibrated) {
  const auto run = [](bool calibrated) {
    EstimatorConfig cfg = load_estimator_config(kYaml);
    if (calibrated) cfg.R_IS = {0, -1, 0, 1, 0, 0, 0, 0, 1};
    ImuOnlyDetector det;
    det.init(cfg);
    std::mt19937 rng(4);
    Estimate e;
    JointCommand cmd;
    int sagittal = 0, coronal = 0;
    int64_t t = 0;
    for (int k = 0; k < 3100; ++k, t += kMs) {
      SensorFrame f = imu_frame(t, k >= 3000 ? -0.5 : 0.0, rng);
      // Link → board: v_board = Rz(90)ᵀ v_link = (v_y, −v_x, v_z).
      const auto g = f.imu.gyro_radps, a = f.imu.accel_mps2;
      f.imu.gyro_radps = {g[1], -g[0], g[2]};
      f.imu.accel_mps2 = {a[1], -a[0], a[2]};
      det.step(f, cmd, t, e);
      if (e.push_onset) {
        sagittal = e.sagittal_dir;
        coronal = e.coronal_dir;
      }
    }
    return std::pair{sagittal, coronal};
  };
  EXPECT_EQ(run(true).first, -1);   // falling backwards, as pushed
  EXPECT_NE(run(false).first, -1);  // uncalibrated, the board's axes mislead it
}

TEST(ImuOnlyDetector, flags_nan_and_stale_imu_and_allocates_nothing) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  ImuOnlyDetector det;
  det.init(cfg);
  std::mt19937 rng(5);
  Estimate e;
  JointCommand cmd;
  rt::AllocScope scope;
  for (int64_t t = 0; t < 1000 * kMs; t += kMs) det.step(imu_frame(t, 0.0, rng), cmd, t, e);
  SensorFrame bad = imu_frame(1000 * kMs, 0.0, rng);
  bad.imu.gyro_radps[1] = std::numeric_limits<double>::quiet_NaN();
  det.step(bad, cmd, 1000 * kMs, e);
  EXPECT_NE(e.flags & kEstImuCorrupt, 0u);
  SensorFrame old = imu_frame(900 * kMs, 0.0, rng);
  det.step(old, cmd, 1001 * kMs, e);
  EXPECT_NE(e.flags & kEstImuStale, 0u);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace poise::est
