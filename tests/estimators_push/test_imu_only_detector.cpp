#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "estimators/model/gravity.hpp"
#include "estimators/model/kinematics.hpp"
#include "estimators/push/imu_only_detector.hpp"
#include "rt/alloc_counter.hpp"

namespace poise::est {
namespace {

const std::string kYaml =
    std::string(POISE_SOURCE_DIR) + "/config/estimators/tigerbot_estimator.yaml";
constexpr int64_t kMs = 1'000'000;

const model::RobotModel& robot() {
  static const model::RobotModel m =
      model::load_robot_model(load_estimator_config(kYaml).robot_yaml);
  return m;
}
const ImuTorqueModel& body() {
  static const ImuTorqueModel b = imu_torque_model(robot());
  return b;
}

SensorFrame imu_frame(int64_t t_ns, double pitch_rate, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 0.005);
  SensorFrame f;
  f.imu.flags = 0;
  f.imu.t_rx_ns = t_ns;
  f.imu.gyro_radps = {0.01 + n(rng), 0.02 + pitch_rate + n(rng), n(rng)};  // with a bias
  f.imu.accel_mps2 = {n(rng), n(rng), 9.81 + n(rng)};
  return f;
}

// One second of a noiseless IMU standing still (the detector learns its bias and reference);
// returns the time of the first cycle after it.
int64_t stand_still_noiseless(ImuOnlyDetector& det, const JointCommand& cmd, Estimate& e) {
  int64_t t = 0;
  for (; t < 1000 * kMs; t += kMs) {
    SensorFrame f;
    f.imu.flags = 0;
    f.imu.t_rx_ns = t;
    f.imu.accel_mps2 = {0, 0, 9.81};
    det.step(f, cmd, t, e);
  }
  return t;
}

TEST(ImuOnlyDetector, detects_a_pitch_rate_push_after_its_sample_count_not_noise) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  ImuOnlyDetector det;
  det.init(cfg, body());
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
    det.init(cfg, body());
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
  det.init(cfg, body());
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
  // Through a push, its window and its classification, and a fall.
  int classified = 0;
  for (int64_t t = 1002 * kMs, k = 0; k < 2000; ++k, t += kMs) {
    const double rate = k < 100 ? 0.02 * static_cast<double>(k) : (k < 1000 ? 0.0 : 3.0);
    det.step(imu_frame(t, rate, rng), cmd, t, e);
    classified += det.classified();
  }
  EXPECT_EQ(classified, 1);
  EXPECT_NE(e.flags & kEstFallen, 0u);
  EXPECT_EQ(scope.allocations(), 0u);
}

// The body about the soles' midpoint: the parallel-axis part alone is M h^2, and M g h is the
// model's own centre of mass over the soles.
TEST(ImuOnlyDetector, torque_model_is_the_standing_body_about_the_soles) {
  const model::RobotModel& m = robot();
  model::RobotData d = model::make_robot_data(m);
  model::forward_kinematics(m, d, m.standing());
  model::center_of_mass(m, d);
  const double sole_z =
      0.5 * ((d.X_PL[m.legs[0].foot] * m.legs[0].p_F_sole).z() +
             (d.X_PL[m.legs[1].foot] * m.legs[1].p_F_sole).z());
  const double h = d.p_P_com.z() - sole_z;
  ASSERT_GT(h, 0.1);
  const ImuTorqueModel& b = body();
  EXPECT_NEAR(b.mgh_Nm, m.mass_kg * model::kGravity_m_s2 * h, 1e-6 * b.mgh_Nm);
  EXPECT_GT(b.I_pitch_kgm2, m.mass_kg * h * h);
  EXPECT_GT(b.I_roll_kgm2, m.mass_kg * h * h);
  EXPECT_LT(b.I_pitch_kgm2, m.mass_kg * m.height_m * m.height_m);
}

// A body turning at a constant angular acceleration: the torque is I·alpha less gravity's part
// of the tilt, in the plane and with the sign of the turn; the other plane reads nothing; the
// class comes from the window's peak by the shared mapping; no current flag is ever raised and
// the IMU cannot tell where (region none).
TEST(ImuOnlyDetector, a_constant_angular_acceleration_reads_as_inertia_times_it_in_its_plane) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  for (int plane = 0; plane < 2; ++plane) {
    for (double sign : {1.0, -1.0}) {
      ImuOnlyDetector det;
      det.init(cfg, body());
      Estimate e;
      JointCommand cmd;
      const double alpha = 15.0;  // rad/s^2, in the tilt's sense (forwards, left)
      const double I = plane == 0 ? body().I_pitch_kgm2 : body().I_roll_kgm2;
      int64_t t = stand_still_noiseless(det, cmd, e);
      double expected = 0;
      bool quiet_before_onset = true;
      double rising_rate = 0;  // while alpha's filter still rises
      for (int k = 1; k <= 120; ++k, t += kMs) {
        SensorFrame f;
        f.imu.flags = 0;
        f.imu.t_rx_ns = t;
        f.imu.accel_mps2 = {0, 0, 9.81};
        const double w = sign * alpha * k * 1e-3;
        if (plane == 0) f.imu.gyro_radps[1] = w;
        else f.imu.gyro_radps[0] = -w;  // a turn towards the left is about -x
        det.step(f, cmd, t, e);
        if (!e.push_active) quiet_before_onset &= e.sagittal_Nm == 0 && e.coronal_Nm == 0;
        if (k == 30) rising_rate = plane == 0 ? e.sagittal_rate_Nmps : e.coronal_rate_Nmps;
        const double tilt = plane == 0 ? e.tilt_pitch_rad : e.tilt_roll_rad;
        expected = sign * I * alpha - body().mgh_Nm * tilt;
      }
      const double got = plane == 0 ? det.sagittal_signed_Nm() : det.coronal_signed_Nm();
      EXPECT_NEAR(got, expected, 0.02 * std::abs(expected)) << plane << " " << sign;
      EXPECT_GT(sign * got, 0.5 * I * alpha);
      // Reported in the plane sums' scale.
      EXPECT_NEAR(plane == 0 ? e.sagittal_Nm : e.coronal_Nm,
                  cfg.imu_plane_sum_scale * std::abs(got), 1e-12);
      EXPECT_LT(plane == 0 ? e.coronal_Nm : e.sagittal_Nm, 1e-9);
      EXPECT_EQ(plane == 0 ? e.sagittal_dir : e.coronal_dir, sign > 0 ? 1 : -1);
      EXPECT_TRUE(e.push_active);
      EXPECT_TRUE(quiet_before_onset);  // nothing reported before the detector's onset
      EXPECT_GT(rising_rate, 0.0);
      // The window has not closed yet; then the body stops turning and it closes.
      EXPECT_EQ(e.magnitude, MagnitudeClass::kNone);
      double peak = 0;
      bool classified = false;
      for (int k = 0; k < 300 && !classified; ++k, t += kMs) {
        peak = std::max(peak, std::hypot(det.sagittal_signed_Nm(), det.coronal_signed_Nm()));
        SensorFrame f;
        f.imu.flags = 0;
        f.imu.t_rx_ns = t;
        f.imu.accel_mps2 = {0, 0, 9.81};
        det.step(f, cmd, t, e);
        classified = det.classified();
      }
      ASSERT_TRUE(classified);
      EXPECT_GE(e.push_Nm, peak);
      EXPECT_EQ(e.magnitude, magnitude_class(cfg, e.push_Nm));
      EXPECT_NE(e.magnitude, MagnitudeClass::kNone);
      EXPECT_EQ(e.flags & (kEstCurrentMissing | kEstCurrentStale | kEstCurrentCorrupt), 0u);
    }
  }
}

// Where, as far as one turning body tells: a push that turns the torso the way the specific
// force shoves it is high (chest R1, side shoulder R9), one that turns it against its shove is
// low (side knee R10; low sagittal: which leg the IMU cannot tell, none).
TEST(ImuOnlyDetector, tells_a_high_push_from_a_low_one_by_the_torsos_turn_against_its_shove) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  const auto region_of = [&](int plane, double shove_sign) {
    ImuOnlyDetector det;
    det.init(cfg, body());
    Estimate e;
    JointCommand cmd;
    int64_t t = stand_still_noiseless(det, cmd, e);
    for (int k = 1; k <= 40; ++k, t += kMs) {
      SensorFrame f;
      f.imu.flags = 0;
      f.imu.t_rx_ns = t;
      // Turning forwards / to the left, shoved forwards / to the left (+1) or the other way.
      const double w = 0.02 * k, a = shove_sign * 1.5;
      f.imu.accel_mps2 = {plane == 0 ? a : 0.0, plane == 1 ? a : 0.0, 9.81};
      if (plane == 0) f.imu.gyro_radps[1] = w;
      else f.imu.gyro_radps[0] = -w;
      det.step(f, cmd, t, e);
    }
    EXPECT_TRUE(e.push_active);
    return e.region;
  };
  EXPECT_EQ(region_of(0, +1), PushRegion::kR1);
  EXPECT_EQ(region_of(0, -1), PushRegion::kNone);
  EXPECT_EQ(region_of(1, +1), PushRegion::kR9);
  EXPECT_EQ(region_of(1, -1), PushRegion::kR10);
}

// poised zeroes its cycle record, estimate included, before every cycle: the detector's output
// must not depend on what the caller's Estimate held, through a push and on cycles without a
// new IMU sample.
TEST(ImuOnlyDetector, writes_the_whole_estimate_every_cycle_whatever_the_caller_held) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  ImuOnlyDetector kept, zeroed;
  kept.init(cfg, body());
  zeroed.init(cfg, body());
  std::mt19937 rng(9);
  Estimate e_kept, e_zeroed;
  JointCommand cmd;
  int differ = 0, sagittal_dir_seen = 0;
  for (int k = 0; k < 1600; ++k) {
    const int64_t t = k * kMs;
    // A push from behind from 1.0 s; the IMU sample arrives every other cycle.
    SensorFrame f = imu_frame((k / 2) * 2 * kMs, k >= 1000 && k < 1100 ? 0.4 : 0.0, rng);
    kept.step(f, cmd, t, e_kept);
    std::memset(static_cast<void*>(&e_zeroed), 0, sizeof e_zeroed);
    zeroed.step(f, cmd, t, e_zeroed);
    differ += std::memcmp(&e_kept, &e_zeroed, sizeof e_kept) != 0;
    if (k > 1050 && k < 1100) sagittal_dir_seen += e_zeroed.sagittal_dir == 1;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(sagittal_dir_seen, 49);  // the push's direction held through it
}

// The classes' one mapping: the thresholds are inclusive upper bounds.
TEST(ImuOnlyDetector, magnitude_class_is_the_estimator_yaml_thresholds) {
  const EstimatorConfig cfg = load_estimator_config(kYaml);
  EXPECT_EQ(magnitude_class(cfg, 0.0), MagnitudeClass::kSoft);
  EXPECT_EQ(magnitude_class(cfg, cfg.soft_max_Nm), MagnitudeClass::kSoft);
  EXPECT_EQ(magnitude_class(cfg, std::nextafter(cfg.soft_max_Nm, 1e9)), MagnitudeClass::kMedium);
  EXPECT_EQ(magnitude_class(cfg, cfg.medium_max_Nm), MagnitudeClass::kMedium);
  EXPECT_EQ(magnitude_class(cfg, cfg.medium_max_Nm + 0.01), MagnitudeClass::kHard);
}

}  // namespace
}  // namespace poise::est
