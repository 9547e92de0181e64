#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "estimators/model/gravity.hpp"
#include "estimators/model/inertial_torque.hpp"
#include "estimators/push/push_estimator.hpp"
#include "rt/alloc_counter.hpp"

namespace poise::est {
namespace {

const std::string kYaml =
    std::string(POISE_SOURCE_DIR) + "/config/estimators/tigerbot_estimator.yaml";
constexpr int64_t kMs = 1'000'000;

// A synthetic TigerBot: each sensed servo draws idle + (|gravity torque| + extra)/K, through the
// RC filter and a noisy 10-bit ADC, at 1 kHz; the IMU reads still (or what the test sets).
class SyntheticRobot {
 public:
  explicit SyntheticRobot(const EstimatorConfig& cfg, const model::RobotModel& m, uint32_t seed)
      : cfg_(cfg), m_(m), data_(model::make_robot_data(m)), rng_(seed) {
    q_ = m.standing();
    tau_g_.assign(q_.size(), 0.0);
    extra_Nm_.fill(0.0);
    v_.fill(-1.0);
  }
  std::array<double, kMaxCurrentChannels> extra_Nm_{};  // per channel, over gravity
  std::vector<double> q_;
  double pitch_rate_ = 0, roll_rate_ = 0, yaw_rate_ = 0;
  std::array<double, 3> accel_{0, 0, 9.81};

  // servo(): the joints follow the command through two lags (a servo's loop and the limbs'
  // inertia) and each servo draws what holding and moving its joint takes, the inertial torque
  // from the model and the motor's no-load current while it turns.
  void servo(double lag_s, double mech_s, double noload_A, double full_speed_radps) {
    servo_ = true;
    lag_s_ = lag_s, mech_s_ = mech_s, noload_A_ = noload_A, full_speed_ = full_speed_radps;
    lag_ = q_act_ = q_;
    dq_.assign(q_.size(), 0.0);
    inertial_.init(m_);
  }

  SensorFrame frame(int64_t t_ns) {
    if (servo_) {
      for (std::size_t j = 0; j < q_.size(); ++j) {
        lag_[j] += (1.0 - std::exp(-1e-3 / lag_s_)) * (q_[j] - lag_[j]);
        const double q = q_act_[j] + (1.0 - std::exp(-1e-3 / mech_s_)) * (lag_[j] - q_act_[j]);
        dq_[j] = (q - q_act_[j]) / 1e-3;
        q_act_[j] = q;
      }
      model::gravity_torque(m_, data_, q_act_, Eigen::Matrix3d::Identity(),
                            model::Support::kDoubleByCom, tau_g_);
      inertial_.step(m_, data_, 1e-3, tau_g_);
    } else {
      model::gravity_torque(m_, data_, q_, Eigen::Matrix3d::Identity(),
                            model::Support::kDoubleByCom, tau_g_);
    }
    std::normal_distribution<double> adc_noise(0.0, 0.5);
    SensorFrame f;
    f.current.t_rx_ns = t_ns;
    f.current.seq = seq_++;
    f.current.flags = 0;
    f.current.n_channels = static_cast<uint16_t>(cfg_.current.n_channels);
    for (int c = 0; c < cfg_.current.n_channels; ++c) {
      const ChannelCalibration& cal = cfg_.current.cal[c];
      const int j = cfg_.channel_joint[c];
      const double tau = std::abs(tau_g_[j]) + 0.02 + extra_Nm_[c];
      const double turning = servo_ ? std::min(1.0, std::abs(dq_[j]) / full_speed_) : 0.0;
      const double i = cal.idle_A + tau / cal.torque_constant_Nm_per_A + noload_A_ * turning;
      const double u = cal.gain_V_per_V * cal.shunt_ohm * i;
      v_[c] = v_[c] < 0 ? u : u + (v_[c] - u) * std::exp(-1e-3 / cal.filter_tau_s);
      const double counts = std::floor(v_[c] / cal.volts_per_count() + adc_noise(rng_));
      f.current.counts[c] = static_cast<uint16_t>(std::clamp(counts, 0.0, 1023.0));
    }
    std::normal_distribution<double> gyro_noise(0.0, 0.004);
    f.imu.flags = 0;
    f.imu.t_rx_ns = t_ns;
    f.imu.gyro_radps = {roll_rate_ + gyro_noise(rng_), pitch_rate_ + gyro_noise(rng_),
                        yaw_rate_ + gyro_noise(rng_)};
    f.imu.accel_mps2 = accel_;
    f.joints.flags = kSampleMissing;
    return f;
  }
  JointCommand command() const {
    JointCommand c;
    c.n_joints = static_cast<uint16_t>(q_.size());
    for (std::size_t j = 0; j < q_.size(); ++j) c.q_rad[j] = q_[j];
    return c;
  }

 private:
  const EstimatorConfig& cfg_;
  const model::RobotModel& m_;
  model::RobotData data_;
  std::mt19937 rng_;
  std::vector<double> tau_g_;
  std::array<double, kMaxCurrentChannels> v_{};
  uint32_t seq_ = 0;
  bool servo_ = false;
  double lag_s_ = 0, mech_s_ = 0, noload_A_ = 0, full_speed_ = 1;
  std::vector<double> lag_, q_act_, dq_;
  model::InertialTorque inertial_;
};

struct PushEstimatorTest : ::testing::Test {
  EstimatorConfig cfg = load_estimator_config(kYaml);
  PushEstimator est;
  std::unique_ptr<SyntheticRobot> robot;
  Estimate e;
  int64_t t = 0;
  void SetUp() override {
    // Independent of what --train last wrote: the rules, untrained magnitude, fixed thresholds.
    cfg.classifier = ClassifierKind::kRules;
    cfg.trained = TrainedParams{};
    cfg.n_onset_directions = 0;
    cfg.onset_Nm = 0.12;
    cfg.onset_roll_Nm = 0.12;
    cfg.end_Nm = 0.06;
    // The synthetic robot takes a commanded pose at once (no servo lag, no inertia): nothing of
    // the robot's own motion to subtract (the OwnMotion tests model it).
    cfg.own_motion.enabled = false;
    reinit();
  }
  // After a change to cfg: a fresh estimator, and a robot built on its model (the old one holds
  // a reference to the model the previous init made).
  void reinit() {
    est.init(cfg);
    robot = std::make_unique<SyntheticRobot>(cfg, est.robot_model(), 11);
  }
  // Runs n ms; returns the cycle index (from this call) of the first onset, or -1.
  int run(int n_ms) {
    int onset = -1;
    for (int k = 0; k < n_ms; ++k, t += kMs) {
      est.step(robot->frame(t), robot->command(), t, e);
      if (e.push_onset && onset < 0) onset = k;
    }
    return onset;
  }
  int ch(const char* short_name) const {
    for (int c = 0; c < cfg.current.n_channels; ++c)
      if (cfg.channel_short[c] == short_name) return c;
    return -1;
  }
  // A half-sine push of 100 ms with per-channel peak torques, the gyro following.
  PushRegion push(std::initializer_list<std::pair<const char*, double>> peaks, double pitch_radps,
                  double roll_radps, double yaw_radps = 0) {
    PushRegion region = PushRegion::kNone;
    for (int k = 0; k < 400; ++k, t += kMs) {
      const double s = k < 100 ? std::sin(M_PI * k / 100.0) : 0.0;
      robot->extra_Nm_.fill(0.0);
      for (const auto& [name, peak] : peaks) robot->extra_Nm_[ch(name)] = peak * s;
      // The body rocks back and returns: the gyro's integral, the tilt, comes back to zero.
      const double g = k > 15 && k < 250 ? std::sin(2.0 * M_PI * (k - 15) / 235.0) : 0.0;
      robot->pitch_rate_ = pitch_radps * g;
      robot->roll_rate_ = roll_radps * g;
      robot->yaw_rate_ = yaw_radps * g;
      est.step(robot->frame(t), robot->command(), t, e);
      if (est.classified()) region = e.region;
    }
    robot->pitch_rate_ = robot->roll_rate_ = robot->yaw_rate_ = 0;
    run(500);
    return region;
  }
};

TEST_F(PushEstimatorTest, learns_the_baseline_then_stands_quietly_without_false_alarms) {
  run(100);
  EXPECT_NE(e.flags & kEstBaselineLearning, 0u);
  EXPECT_EQ(run(20000), -1);
  EXPECT_EQ(e.flags & kEstBaselineLearning, 0u);
  EXPECT_EQ(e.flags & kEstimateUnsafe, 0u);
  EXPECT_LT(e.sagittal_Nm, 0.1);
  EXPECT_NEAR(e.load_share_left, 0.5, 0.05);
  EXPECT_EQ(e.n_channels, 11);
  EXPECT_EQ(e.n_joints, 13);
}

TEST_F(PushEstimatorTest, external_torque_is_what_the_current_carries_beyond_gravity) {
  run(1000);
  robot->extra_Nm_[ch("RAL")] = 0.8;
  run(400);  // settled through the RC filter
  const int j = est.robot_model().joint_index("r_ankle_pitch");
  EXPECT_NEAR(e.tau_ext_Nm[j], 0.8, 0.03);
  EXPECT_NEAR(e.sagittal_Nm, 0.8, 0.08);
  EXPECT_LT(e.coronal_Nm, 0.08);
  // The thesis's counts: 0.8 N·m / K = 1.16 A = 380 counts over the standing sum.
  EXPECT_NEAR(e.sagittal_counts, 0.8 / 0.69 / (5.0 / 1024 / 1.6), 25);
}

TEST_F(PushEstimatorTest, chest_push_is_detected_quickly_and_classified_r1_with_direction) {
  run(1000);
  const int64_t t_push = t;
  int64_t onset_ns = -1;
  PushRegion r = PushRegion::kNone;
  for (int k = 0; k < 400; ++k, t += kMs) {
    const double s = k < 100 ? std::sin(M_PI * k / 100.0) : 0.0;
    robot->extra_Nm_[ch("LAL")] = robot->extra_Nm_[ch("RAL")] = 1.0 * s;
    robot->extra_Nm_[ch("LK")] = robot->extra_Nm_[ch("RK")] = 0.5 * s;
    robot->extra_Nm_[ch("LH")] = robot->extra_Nm_[ch("RH")] = 0.4 * s;
    // Pushed from the front: it rocks backwards and returns.
    robot->pitch_rate_ = k > 15 && k < 250 ? -0.4 * std::sin(2.0 * M_PI * (k - 15) / 235.0) : 0.0;
    est.step(robot->frame(t), robot->command(), t, e);
    if (e.push_onset) onset_ns = t;
    if (est.classified()) r = e.region;
  }
  ASSERT_GT(onset_ns, 0);
  EXPECT_LT(static_cast<double>(onset_ns - t_push) * 1e-6, 30.0);
  EXPECT_EQ(r, PushRegion::kR1);
  EXPECT_EQ(e.sagittal_dir, -1);
  EXPECT_EQ(e.magnitude, MagnitudeClass::kSoft);
  EXPECT_GT(e.push_Nm, 1.0);
}

// The ramp fit (detector.kind ramp_fit): a current step behind the 47 ms RC shows as the step's
// size once the window lies wholly after it, long before the filtered counts get there
// (after 10 ms they have 19 % of it).
TEST_F(PushEstimatorTest, ramp_fit_reads_a_current_step_through_the_rc_filter_within_its_window) {
  ASSERT_EQ(cfg.onset_detector, OnsetDetector::kRampFit);
  cfg.onset_Nm = cfg.onset_roll_Nm = 10.0;  // no onset: watch the statistic alone
  reinit();
  run(1000);
  EXPECT_LT(est.detection_Nm(), 0.03);
  EXPECT_LT(est.detection_roll_Nm(), 0.03);
  robot->extra_Nm_[ch("RAL")] = 0.3;
  run(cfg.ramp_window_samples);
  // K·Δi with Δi the current's change: the extra torque (idle and gravity did not change).
  EXPECT_NEAR(est.detection_Nm(), 0.3, 0.045);
  EXPECT_LT(est.detection_roll_Nm(), 0.03);
}

TEST_F(PushEstimatorTest, ramp_fit_judges_the_roll_channels_against_their_own_threshold) {
  cfg.onset_Nm = 10.0;
  cfg.onset_roll_Nm = 0.1;
  reinit();
  run(1000);
  robot->extra_Nm_[ch("LAR")] = 0.3;
  const int onset = run(100);
  EXPECT_GE(onset, 0);
  EXPECT_LT(onset, cfg.ramp_window_samples);
  EXPECT_LT(est.detection_Nm(), 0.05);
}

// An onset direction (OnsetDirection): both hips together. A push that loads them so crosses
// the direction's threshold before the pitch norm crosses its own; untuned (threshold 0) the
// direction is measured and never fires.
TEST_F(PushEstimatorTest, an_onset_direction_finds_a_push_along_it_before_the_norm_does) {
  auto onset_of_a_hip_push = [&](int n_directions, double threshold_Nm) {
    cfg.n_onset_directions = n_directions;
    cfg.onset_direction[0] = {};
    cfg.onset_direction[0].region = 1;
    cfg.onset_direction[0].w[static_cast<std::size_t>(ch("LH"))] = M_SQRT1_2;
    cfg.onset_direction[0].w[static_cast<std::size_t>(ch("RH"))] = M_SQRT1_2;
    cfg.onset_direction[0].onset_Nm = threshold_Nm;
    reinit();
    t = 0;
    run(1000);
    double seen_Nm = 0;
    for (int k = 0; k < 200; ++k, t += kMs) {
      robot->extra_Nm_[ch("LH")] = robot->extra_Nm_[ch("RH")] = 0.6 * std::min(1.0, k / 100.0);
      est.step(robot->frame(t), robot->command(), t, e);
      if (n_directions > 0) seen_Nm = std::max(seen_Nm, est.onset_direction_Nm(0));
      if (e.push_onset) return std::make_pair(k, seen_Nm);
    }
    return std::make_pair(-1, seen_Nm);
  };
  const auto [norm_only, unused] = onset_of_a_hip_push(0, 0.0);
  const auto [untuned, measured_Nm] = onset_of_a_hip_push(1, 0.0);
  const auto [along, seen_Nm] = onset_of_a_hip_push(1, 0.06);
  ASSERT_GT(norm_only, 0);
  EXPECT_EQ(untuned, norm_only);
  EXPECT_GT(measured_Nm, 0.1);  // the direction's statistic, past the pitch threshold by then
  EXPECT_GT(along, 0);
  EXPECT_LT(along, norm_only);
  EXPECT_GT(seen_Nm, 0.06);
}

TEST_F(PushEstimatorTest, lead_lag_detector_still_finds_the_chest_push) {
  cfg.onset_detector = OnsetDetector::kLeadLag;
  cfg.onset_samples = 3;
  reinit();
  run(1000);
  const int onset = [&] {
    for (int k = 0; k < 100; ++k, t += kMs) {
      const double s = std::sin(M_PI * k / 100.0);
      robot->extra_Nm_[ch("LAL")] = robot->extra_Nm_[ch("RAL")] = 1.0 * s;
      est.step(robot->frame(t), robot->command(), t, e);
      if (e.push_onset) return k;
    }
    return -1;
  }();
  EXPECT_GE(onset, 0);
  EXPECT_LT(onset, 40);
}

TEST_F(PushEstimatorTest, features_keep_the_time_course_of_each_channel_over_the_window) {
  run(1000);
  // A push that loads the right ankle at once and the left hip only later.
  bool seen = false;
  PushFeatures f;
  for (int k = 0; k < 400; ++k, t += kMs) {
    robot->extra_Nm_.fill(0.0);
    robot->extra_Nm_[ch("RAL")] = k < 100 ? 1.0 * std::sin(M_PI * k / 100.0) : 0.0;
    robot->extra_Nm_[ch("LH")] = k >= 100 && k < 250 ? 0.6 : 0.0;
    est.step(robot->frame(t), robot->command(), t, e);
    if (est.classified()) {
      seen = true;
      f = est.features();
    }
  }
  ASSERT_TRUE(seen);
  const int ral = ch("RAL"), lh = ch("LH");
  int n = 0;
  for (int q = 0; q < kFeatureSegments; ++q) n += f.seg_n[q];
  EXPECT_NEAR(n, cfg.classify_s * 1000, 2);  // every fresh sample of the window, once
  auto mean = [&](int q, int c) { return f.seg_sum_Nm[q][c] / std::max(1, f.seg_n[q]); };
  EXPECT_GT(mean(0, ral), 0.3);                    // the ankle first ...
  EXPECT_LT(std::abs(mean(0, lh)), 0.05);          // ... the hip not yet ...
  EXPECT_GT(mean(kFeatureSegments - 1, lh), 0.4);  // ... then the hip, the ankle done
  EXPECT_LT(mean(kFeatureSegments - 1, ral), 0.2);
  std::vector<double> x(static_cast<std::size_t>(PushFeatures::size(f.n_channels)));
  f.to_vector(x);
  for (double v : x) EXPECT_TRUE(std::isfinite(v));
  // The magnitude regression's inputs: the early load is the first segments' sum.
  std::array<double, kMagnitudeInputs> u{};
  f.magnitude_inputs(cfg.waist_channel, u);
  EXPECT_NEAR(u[3], f.segment_load_Nm(0, cfg.waist_channel), 1e-12);
  EXPECT_GT(u[3], 0.3);
  for (int q = 0; q < kFeatureSegments; ++q) {
    EXPECT_NEAR(u[3 + q], f.segment_load_Nm(q, cfg.waist_channel), 1e-12);
    EXPECT_NEAR(u[4 + kFeatureSegments + q],
                std::abs(f.seg_gyro_rad[q][0]) + std::abs(f.seg_gyro_rad[q][1]), 1e-12);
  }
  EXPECT_DOUBLE_EQ(u[3 + kFeatureSegments], 0.0);  // the synthetic robot's command holds the pose
  EXPECT_DOUBLE_EQ(u[kMagnitudeInputs - 1], 1.0);
}

TEST_F(PushEstimatorTest, rules_tell_shin_thigh_shoulder_and_coronal_pushes_apart) {
  // The rules with their documented default ratios (the shipped YAML tunes them on the sim).
  cfg.rules = RuleParams{};
  reinit();
  // init() loads a new model; the synthetic robot must not keep the freed one.
  robot = std::make_unique<SyntheticRobot>(cfg, est.robot_model(), 11);
  run(1000);
  EXPECT_EQ(push({{"RAL", 1.2}}, -0.3, 0), PushRegion::kR5);
  EXPECT_EQ(push({{"LAL", 1.0}, {"LH", 0.8}}, -0.3, 0), PushRegion::kR6);
  EXPECT_EQ(push({{"LAL", 0.8}, {"RAL", 0.8}, {"LH", 0.3}, {"RH", 0.3}}, -0.3, 0, -0.1),
            PushRegion::kR2);
  EXPECT_EQ(push({{"LAL", 0.8}, {"RAL", 0.8}, {"LH", 0.02}, {"RH", 0.02}}, -0.3, 0),
            PushRegion::kR8);
  EXPECT_EQ(push({{"LAR", 1.2}, {"RAR", 1.0}, {"LLR", 0.2}, {"RLR", 0.2}}, 0, 0.3),
            PushRegion::kR9);
  EXPECT_EQ(push({{"LAR", 0.8}, {"RAR", 0.7}, {"LLR", 0.7}, {"RLR", 0.6}}, 0, 0.3),
            PushRegion::kR10);
}

TEST_F(PushEstimatorTest, a_foot_slip_is_not_a_push) {
  run(1000);
  bool slip = false, active_after = false;
  for (int k = 0; k < 400; ++k, t += kMs) {
    const double s = k < 80 ? std::sin(M_PI * k / 80.0) : 0.0;
    robot->extra_Nm_[ch("RAR")] = 1.0 * s;  // the right foot pushes sideways, the body is still
    robot->extra_Nm_[ch("RLR")] = 0.6 * s;
    est.step(robot->frame(t), robot->command(), t, e);
    if (est.classified()) {
      EXPECT_EQ(e.region, PushRegion::kNone);
      slip = (e.flags & kEstFootSlip) != 0;
    }
    if (k > 300) active_after = active_after || e.push_active;
  }
  EXPECT_TRUE(slip);
  EXPECT_FALSE(active_after);
}

TEST_F(PushEstimatorTest, falling_is_flagged_and_is_no_push) {
  run(1000);
  robot->accel_ = {-9.81 * std::sin(0.8), 0, 9.81 * std::cos(0.8)};  // tipped 0.8 rad forwards
  run(2000);
  EXPECT_NE(e.flags & kEstFallen, 0u);
  robot->extra_Nm_[ch("LAL")] = robot->extra_Nm_[ch("RAL")] = 2.0;  // lying on it: no push
  EXPECT_EQ(run(1000), -1);
  EXPECT_NE(e.flags & kEstFallen, 0u);
  EXPECT_GT(e.tilt_pitch_rad, 0.7);
}

// The tilt's two parts agree on the roll sense: the robot leans 0.1 rad to its left over
// 200 ms (gyro about −x, gravity tipping towards −y) and stays there; the tilt follows it and
// stays, positive left, instead of the accelerometer pulling one way and the gyro the other.
TEST_F(PushEstimatorTest, roll_tilt_from_gyro_and_accelerometer_agree_positive_left) {
  run(1000);
  constexpr double kLean_rad = 0.1;
  for (int k = 0; k < 200; ++k) {
    const double a = kLean_rad * (k + 1) / 200.0;
    robot->roll_rate_ = -kLean_rad / 0.2;
    robot->accel_ = {0, -9.81 * std::sin(a), 9.81 * std::cos(a)};
    run(1);
  }
  EXPECT_NEAR(e.tilt_roll_rad, kLean_rad, 0.015);
  robot->roll_rate_ = 0;
  run(2000);
  EXPECT_NEAR(e.tilt_roll_rad, kLean_rad, 0.01);
}

TEST_F(PushEstimatorTest,
       reports_the_specific_force_change_from_standing_positive_forwards_and_left) {
  run(1000);
  EXPECT_NEAR(e.accel_fwd_mps2, 0.0, 1e-9);
  EXPECT_NEAR(e.accel_left_mps2, 0.0, 1e-9);
  const auto standing = robot->accel_;
  robot->accel_ = {standing[0] + 2.0, standing[1] - 0.5, standing[2]};  // shoved forwards, right
  run(1);
  EXPECT_NEAR(e.accel_fwd_mps2, 2.0, 1e-9);
  EXPECT_NEAR(e.accel_left_mps2, -0.5, 1e-9);
}

TEST_F(PushEstimatorTest, an_off_centre_pose_moves_the_expected_currents_not_the_push_detector) {
  run(1000);
  // The commanded pose leans on the left leg: hip rolls shift the pelvis over the left foot. The
  // currents follow the model's gravity torque (the synthetic robot draws exactly that).
  const auto& m = est.robot_model();
  for (int k = 0; k < 2000; ++k) {
    const double a = 0.12 * std::min(1.0, k / 1500.0);
    robot->q_[m.joint_index("l_hip_roll")] = a;
    robot->q_[m.joint_index("r_hip_roll")] = a;
    robot->q_[m.joint_index("l_ankle_roll")] = -a;
    robot->q_[m.joint_index("r_ankle_roll")] = -a;
    est.step(robot->frame(t), robot->command(), t, e);
    EXPECT_FALSE(e.push_onset) << k;
    t += kMs;
  }
  EXPECT_GT(std::abs(e.load_share_left - 0.5), 0.1);
  EXPECT_LT(e.coronal_Nm, 0.1);
}

TEST_F(PushEstimatorTest, flags_saturated_nan_stale_and_corrupt_inputs) {
  run(1000);
  SensorFrame f = robot->frame(t);
  f.current.counts[3] = 1023;
  est.step(f, robot->command(), t, e);
  EXPECT_NE(e.flags & kEstSaturated, 0u);
  EXPECT_EQ(e.saturated_mask, 1u << 3);
  t += kMs;
  f = robot->frame(t);
  f.current.counts[2] = 4000;
  est.step(f, robot->command(), t, e);
  EXPECT_NE(e.flags & kEstCurrentCorrupt, 0u);
  t += kMs;
  f = robot->frame(t);
  f.imu.accel_mps2[2] = std::numeric_limits<double>::quiet_NaN();
  est.step(f, robot->command(), t, e);
  EXPECT_NE(e.flags & kEstImuCorrupt, 0u);
  EXPECT_TRUE(std::isfinite(e.tilt_pitch_rad));
  t += kMs;
  f = robot->frame(t - 200 * kMs);
  est.step(f, robot->command(), t, e);
  EXPECT_NE(e.flags & kEstCurrentStale, 0u);
  EXPECT_NE(e.flags & kEstImuStale, 0u);
  t += kMs;
  f = robot->frame(t);
  f.current.flags = kSampleMissing;
  est.step(f, robot->command(), t, e);
  EXPECT_NE(e.flags & kEstCurrentMissing, 0u);
  t += kMs;
  run(10);
  EXPECT_EQ(e.flags & kEstimateUnsafe, 0u);
}

TEST_F(PushEstimatorTest, step_allocates_nothing_through_quiet_push_and_classification) {
  run(1000);
  ASSERT_TRUE(rt::alloc_counting_active());
  rt::AllocScope scope;
  push({{"LAL", 1.0}, {"RAL", 1.0}, {"LH", 0.4}, {"RH", 0.4}}, -0.3, 0);
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST_F(PushEstimatorTest, an_event_no_larger_than_the_onset_threshold_is_withdrawn_and_marked) {
  run(1000);
  // The knees' currents jump (the ramp fit's pitch channels see it) but the ankles, whose sum is
  // the untrained magnitude, stay quiet: an event with nothing about the feet is not a push.
  bool withdrawn = false, active_after = false;
  for (int k = 0; k < 400; ++k, t += kMs) {
    const double s = k < 80 ? std::sin(M_PI * k / 80.0) : 0.0;
    robot->extra_Nm_[ch("LK")] = 0.4 * s;
    robot->extra_Nm_[ch("RK")] = 0.4 * s;
    est.step(robot->frame(t), robot->command(), t, e);
    if (est.classified()) {
      EXPECT_EQ(e.region, PushRegion::kNone);
      EXPECT_EQ(e.magnitude, MagnitudeClass::kNone);
      EXPECT_EQ(e.push_Nm, 0.0);
      withdrawn = (e.flags & kEstWithdrawn) != 0;
    }
    if (est.classified() || k > 250) active_after = active_after || e.push_active;
  }
  EXPECT_TRUE(withdrawn);
  EXPECT_FALSE(active_after);
  // A real push is not withdrawn.
  push({{"LAL", 1.0}, {"RAL", 1.0}, {"LH", 0.4}, {"RH", 0.4}}, -0.3, 0);
  EXPECT_EQ(e.flags & kEstWithdrawn, 0u);
}

TEST_F(PushEstimatorTest, a_smaller_event_while_the_body_still_sways_is_the_rebound_not_a_push) {
  run(1000);
  // A push, then the body keeps rocking (gyro above settled_radps; at 20 Hz, so that the tilt it
  // integrates stays too small to move the gravity torque) and 0.7 s after the push a smaller
  // load on the ankles comes and goes: the rebound, withdrawn and marked.
  auto event = [&](double peak_Nm, bool sway) {
    bool kept = false, withdrawn = false;
    for (int k = 0; k < 700; ++k, t += kMs) {
      const double s = k < 100 ? std::sin(M_PI * k / 100.0) : 0.0;
      robot->extra_Nm_[ch("LAL")] = robot->extra_Nm_[ch("RAL")] = peak_Nm * s;
      robot->pitch_rate_ = sway ? 0.08 * std::sin(2.0 * M_PI * k / 50.0) : 0.0;
      est.step(robot->frame(t), robot->command(), t, e);
      if (est.classified()) {
        withdrawn = (e.flags & kEstWithdrawn) != 0;
        kept = !withdrawn && e.region != PushRegion::kNone;
      }
    }
    EXPECT_NE(kept, withdrawn);
    return kept;
  };
  EXPECT_TRUE(event(1.0, true));
  EXPECT_FALSE(event(0.6, true));  // the rebound
  EXPECT_TRUE(event(1.5, true));   // larger than the push before it: a new push
  robot->pitch_rate_ = 0;
  run(1000);                       // the body comes to rest
  EXPECT_TRUE(event(0.6, false));  // now a smaller push is a push
}

TEST_F(PushEstimatorTest, the_window_records_how_far_the_controller_moved_the_legs) {
  // The magnitude regression's own-motion input: after the onset the command bends one knee by
  // 0.1 rad; at the classification the window's commanded motion is that 0.1 rad.
  run(1000);
  const int knee = est.robot_model().joint_index("l_knee");
  const double q0 = robot->q_[knee];
  bool seen = false;
  for (int k = 0; k < 400 && !seen; ++k, t += kMs) {
    robot->extra_Nm_[ch("LAL")] = robot->extra_Nm_[ch("RAL")] =
        k < 100 ? 1.0 * std::sin(M_PI * k / 100.0) : 0.0;
    if (k >= 60) robot->q_[knee] = q0 + 0.1 * std::min(1.0, (k - 60) / 50.0);
    est.step(robot->frame(t), robot->command(), t, e);
    if (est.classified()) {
      seen = true;
      EXPECT_NEAR(est.features().cmd_move_rad, 0.1, 1e-9);
      std::array<double, kMagnitudeInputs> u{};
      est.features().magnitude_inputs(cfg.waist_channel, u);
      EXPECT_NEAR(u[3 + kFeatureSegments], 0.1, 1e-9);
    }
  }
  EXPECT_TRUE(seen);
}

// A new stance (baseline.relearn): the controller lifts the left leg (a step), puts it down and
// brings it back, and the robot then stands still with standing currents the start-up baseline
// does not know (the feet and the servos' play re-seated): 0.4 N·m more on every coronal
// channel, 0.1 N·m on the sagittal ones.
struct NewStance : PushEstimatorTest {
  void step_and_return(int away_ms) {
    const int knee = est.robot_model().joint_index("l_knee");
    const int hip = est.robot_model().joint_index("l_hip_pitch");
    const double q_knee = robot->q_[knee], q_hip = robot->q_[hip];
    for (int k = 0; k < away_ms; ++k, t += kMs) {
      const double lift = std::sin(M_PI * k / away_ms);
      robot->q_[knee] = q_knee + 0.4 * lift;
      robot->q_[hip] = q_hip - 0.2 * lift;
      est.step(robot->frame(t), robot->command(), t, e);
    }
    robot->q_[knee] = q_knee;
    robot->q_[hip] = q_hip;
  }
  void reseated(double coronal_Nm, double sagittal_Nm) {
    for (const char* c : {"LAR", "RAR", "LLR", "RLR"}) robot->extra_Nm_[ch(c)] = coronal_Nm;
    for (const char* c : {"LAL", "RAL", "LH", "RH"}) robot->extra_Nm_[ch(c)] = sagittal_Nm;
  }
};

TEST_F(NewStance, a_step_and_its_return_relearn_the_standing_baseline) {
  run(1000);
  step_and_return(300);
  reseated(0.4, 0.1);
  run(300);  // still, but not yet for still_s + learn_s (0.5 s)
  EXPECT_GT(e.coronal_Nm, 1.4);
  EXPECT_EQ(est.baseline_relearned(), 0);
  run(1700);
  EXPECT_EQ(est.baseline_relearned(), 1);
  EXPECT_LT(e.coronal_Nm, 0.1);
  EXPECT_LT(e.sagittal_Nm, 0.1);
  EXPECT_FALSE(e.push_active);
  // Learned over the new stance: the same push reads as before.
  const int j = est.robot_model().joint_index("r_ankle_pitch");
  robot->extra_Nm_[ch("RAL")] = 0.1 + 0.8;
  run(400);
  EXPECT_NEAR(e.tau_ext_Nm[j], 0.8, 0.03);
}

TEST_F(NewStance, without_relearning_the_old_baseline_keeps_reading_a_push) {
  cfg.relearn.enabled = false;
  reinit();
  run(1000);
  step_and_return(300);
  reseated(0.4, 0.1);
  run(2000);
  EXPECT_GT(e.coronal_Nm, 1.4);
}

TEST_F(NewStance, a_lean_on_a_robot_whose_legs_have_not_moved_is_never_learned) {
  run(1000);
  // Leant on slowly over a second, then held: the standing robot's legs never move.
  for (int k = 0; k < 1000; ++k, t += kMs) {
    reseated(0.4 * k / 1000.0, 0.0);
    est.step(robot->frame(t), robot->command(), t, e);
  }
  run(5000);
  EXPECT_EQ(est.baseline_relearned(), 0);
  EXPECT_GT(e.coronal_Nm, 1.4);
}

TEST_F(NewStance, a_slow_push_after_a_return_is_not_learned) {
  run(1000);
  step_and_return(300);
  // Growing at 0.25 N·m/s per coronal channel from the return on, to 1 N·m each: the window's
  // halves (0.1 s apart) differ by 0.025 N·m (steady_Nm 0.02) while it grows, and beyond
  // 0.5 N·m a channel would move further than max_shift_Nm.
  for (int k = 0; k < 4000; ++k, t += kMs) {
    reseated(0.25 * k / 1000.0, 0.0);
    est.step(robot->frame(t), robot->command(), t, e);
  }
  run(3000);  // then held
  EXPECT_EQ(est.baseline_relearned(), 0);
  EXPECT_GT(est.baseline_relearn_refused(), 0);
  EXPECT_GT(e.coronal_Nm, 3.5);
}

TEST_F(NewStance, still_away_from_the_pose_the_baseline_was_learned_in_is_not_a_new_stance) {
  // A controller holding a countering pose (here the knee 0.2 rad bent) while something leans on
  // the robot: the legs moved but did not come back, so nothing is learned.
  run(1000);
  const int knee = est.robot_model().joint_index("l_knee");
  robot->q_[knee] += 0.2;
  reseated(0.3, 0.0);
  run(4000);
  EXPECT_EQ(est.baseline_relearned(), 0);
}

// After a lunge and its return the servos settle about their new position for a while: the
// currents ripple by more than quiet standing's and the ramp fit's change stays above its
// threshold, though the robot is still and the ripple averages out. The re-seated stance is
// learned all the same: the still test asks for a gyro at rest, not for the onset statistic below
// its thresholds (the window's steady halves and the bound refuse a growing or leant push).
TEST_F(NewStance, a_stance_whose_currents_ripple_after_the_return_is_learned) {
  ASSERT_EQ(cfg.onset_detector, OnsetDetector::kRampFit);
  run(1000);
  step_and_return(300);
  // 10 Hz, 0.6 N·m on the knees' and hips' pitch channels: whole periods in each 0.1 s half.
  double peak_Nm = 0;
  for (int k = 0; k < 2000; ++k, t += kMs) {
    reseated(0.4, 0.1);
    const double ripple_Nm = 0.6 * std::sin(2.0 * M_PI * 10.0 * k / 1000.0);
    for (const char* c : {"LH", "RH"}) robot->extra_Nm_[ch(c)] = 0.1 + ripple_Nm;
    est.step(robot->frame(t), robot->command(), t, e);
    if (k > 200) peak_Nm = std::max(peak_Nm, est.detection_Nm());
  }
  EXPECT_GT(peak_Nm, cfg.onset_Nm);  // the onset statistic did not fall below its threshold
  EXPECT_EQ(est.baseline_relearned(), 1);
  EXPECT_LT(e.coronal_Nm, 0.1);
}

TEST_F(NewStance, relearning_allocates_nothing) {
  run(1000);
  ASSERT_TRUE(rt::alloc_counting_active());
  rt::AllocScope scope;
  step_and_return(300);
  reseated(0.4, 0.1);
  run(2000);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(est.baseline_relearned(), 1);
}

// The robot moves itself: a fast squat and back, commanded, with the servos lagging the command
// and drawing the torque that accelerates the links (the synthetic robot's servo()).
struct OwnMotion : PushEstimatorTest {
  void SetUp() override {
    PushEstimatorTest::SetUp();
    cfg.own_motion.enabled = true;
    reinit();
    const OwnMotionConfig& om = cfg.own_motion;
    robot->servo(om.tracking_lag_s, om.mechanical_lag_s, om.noload_A, om.noload_full_speed_radps);
  }
  // Knees +0.3 rad (hips and ankles −0.15: the soles stay flat) in 60 ms, held, and back.
  int squat_and_back() {
    const auto& m = est.robot_model();
    const std::vector<double>& standing = m.standing();
    int onsets = 0;
    for (int k = 0; k < 1200; ++k, t += kMs) {
      const double s = k < 60 ? k / 60.0 : k < 500 ? 1.0 : k < 560 ? (560 - k) / 60.0 : 0.0;
      for (const char* side : {"l_", "r_"}) {
        const std::string p(side);
        robot->q_[m.joint_index(p + "knee")] = standing[m.joint_index(p + "knee")] + 0.3 * s;
        robot->q_[m.joint_index(p + "hip_pitch")] =
            standing[m.joint_index(p + "hip_pitch")] - 0.15 * s;
        robot->q_[m.joint_index(p + "ankle_pitch")] =
            standing[m.joint_index(p + "ankle_pitch")] - 0.15 * s;
      }
      est.step(robot->frame(t), robot->command(), t, e);
      onsets += e.push_onset;
    }
    return onsets;
  }
};

TEST_F(OwnMotion, a_commanded_squat_and_its_return_are_not_pushes) {
  run(1000);
  EXPECT_EQ(squat_and_back(), 0);
  EXPECT_FALSE(e.push_active);
}

TEST_F(OwnMotion, without_the_compensation_the_same_squat_reads_as_pushes) {
  cfg.own_motion.enabled = false;
  reinit();
  const OwnMotionConfig& om = cfg.own_motion;
  robot->servo(om.tracking_lag_s, om.mechanical_lag_s, om.noload_A, om.noload_full_speed_radps);
  run(1000);
  EXPECT_GE(squat_and_back(), 1);
}

TEST_F(OwnMotion, a_push_during_a_commanded_motion_is_still_found) {
  run(1000);
  const auto& m = est.robot_model();
  const int knee = m.joint_index("l_knee");
  const double q0 = robot->q_[knee];
  int onsets = 0;
  for (int k = 0; k < 400; ++k, t += kMs) {
    robot->q_[knee] = q0 + 0.1 * std::min(1.0, k / 100.0);  // a slow knee bend meanwhile
    const double s = k >= 150 && k < 250 ? std::sin(M_PI * (k - 150) / 100.0) : 0.0;
    robot->extra_Nm_[ch("LAL")] = robot->extra_Nm_[ch("RAL")] = 1.0 * s;
    est.step(robot->frame(t), robot->command(), t, e);
    if (e.push_onset) {
      ++onsets;
      EXPECT_GE(k, 150);
    }
  }
  EXPECT_EQ(onsets, 1);
}

TEST_F(OwnMotion, step_allocates_nothing_while_the_robot_moves_itself) {
  run(1000);
  ASSERT_TRUE(rt::alloc_counting_active());
  rt::AllocScope scope;
  squat_and_back();
  push({{"LAL", 1.0}, {"RAL", 1.0}, {"LH", 0.4}, {"RH", 0.4}}, -0.3, 0);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace poise::est
