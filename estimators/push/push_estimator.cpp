#include "estimators/push/push_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "estimators/model/gravity.hpp"
#include "estimators/push/lda_classifier.hpp"
#include "estimators/push/rule_classifier.hpp"

namespace poise::est {
namespace {

bool finite3(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

int8_t sign_of(double v, double deadband) {
  if (v > deadband) return 1;
  if (v < -deadband) return -1;
  return 0;
}

constexpr double kDirDeadband_radps = 0.05;
constexpr double kMaxActive_s = 3.0;     // a push that never ends is ended here
constexpr double kFloorTau_s = 0.5;      // the lead-lag statistic's quiet floor
constexpr double kEndSmoothing_s = 0.03;  // the end of a push is judged on a smoothed sum
constexpr uint32_t kCurrentFlags = kEstCurrentMissing | kEstCurrentStale | kEstCurrentCorrupt;
constexpr uint32_t kImuFlags = kEstImuMissing | kEstImuStale | kEstImuCorrupt;

}  // namespace

void PushEstimator::init(const EstimatorConfig& cfg) {
  init(cfg, std::make_shared<const model::RobotModel>(model::load_robot_model(cfg.robot_yaml)));
}

void PushEstimator::init(const EstimatorConfig& cfg,
                         std::shared_ptr<const model::RobotModel> model) {
  cfg_ = cfg;
  model_ = std::move(model);
  magnitude_ = cfg_.trained.magnitude_for(cfg_.controller);
  data_ = model::make_robot_data(*model_);
  inertial_.init(*model_);
  conv_.init(cfg_.current);
  base_i_.init(cfg_.baseline);
  base_raw_.init(cfg_.baseline);
  base_r_.init(cfg_.baseline);
  st_ = State{};
  const std::vector<double>& standing = model_->standing();
  for (std::size_t j = 0; j < standing.size() && j < st_.torque.q_rad.size(); ++j)
    st_.torque.q_rad[j] = standing[j];
  // The ramp fit's shape: an RC's response to a current step at the window's start, sampled at
  // the board's period, g_j = 1 − exp(−j·T/τ). For τ ≫ window it is the ramp j·T/τ; for a fast
  // board (τ ≪ window) it is a step, and the fit a difference of means.
  ramp_shape_ = RampShape{};
  for (const auto& leg : cfg_.leg_channel)
    for (LegRole role : kRollRoles)
      if (leg[role] >= 0) ramp_shape_.roll_mask |= 1u << leg[role];
  for (int c = 0; c < cfg_.current.n_channels; ++c) {
    const double tau_s = cfg_.current.cal[c].filter_tau_s;
    for (int j = 0; j < cfg_.ramp_window_samples; ++j) {
      const double tj = static_cast<double>(j + 1) * cfg_.ramp_sample_period_s;
      const double g = tau_s > 0 ? 1.0 - std::exp(-tj / tau_s) : 1.0;
      ramp_shape_.w[c][j] = g;
      ramp_shape_.w_sum[c] += g;
      ramp_shape_.w2[c] += g * g;
    }
  }
}

void PushEstimator::update_ramp_fit() {
  // Least squares of x_j − ref = A·g_j over the window, ref the reference samples' mean:
  // A = Σ g_j (x_j − ref) / Σ g_j², the current's change (A) had it stepped at the window's start.
  RampState& rs = st_.ramp;
  const CurrentReading& reading = st_.reading;
  const int n = cfg_.current.n_channels;
  const int N = cfg_.ramp_window_samples, M = cfg_.ramp_reference_samples, L = N + M;
  // With own_motion the fit sees the current beyond what the commanded motion draws.
  for (int c = 0; c < n; ++c)
    rs.ring_A[c][rs.head] =
        reading.raw_A[c] - (cfg_.own_motion.enabled
                                ? st_.motion.rc_Nm[c] / cfg_.current.cal[c].torque_constant_Nm_per_A
                                : 0.0);
  rs.head = (rs.head + 1) % L;
  if (rs.n < L) ++rs.n;
  rs.pitch_Nm = rs.roll_Nm = 0;
  rs.change_Nm.fill(0.0);
  rs.direction_Nm.fill(0.0);
  rs.direction_over = false;
  if (rs.n < L) return;
  double pitch2 = 0, roll2 = 0;
  for (int c = 0; c < n; ++c) {
    if (c == cfg_.waist_channel || (reading.saturated_mask & (1u << c)) != 0) continue;
    const std::array<double, kMaxRampSamples>& ring = rs.ring_A[c];
    // rs.head is now the oldest sample: M reference samples, then the N of the window.
    double ref = 0;
    for (int k = 0; k < M; ++k) ref += ring[(rs.head + k) % L];
    ref /= M;
    double proj = 0;
    for (int j = 0; j < N; ++j) proj += ramp_shape_.w[c][j] * ring[(rs.head + M + j) % L];
    const double di_A = (proj - ref * ramp_shape_.w_sum[c]) / ramp_shape_.w2[c];
    const double dtau_Nm = cfg_.current.cal[c].torque_constant_Nm_per_A * di_A;
    rs.change_Nm[c] = dtau_Nm;
    ((ramp_shape_.roll_mask & (1u << c)) != 0 ? roll2 : pitch2) += dtau_Nm * dtau_Nm;
  }
  rs.pitch_Nm = std::sqrt(pitch2);
  rs.roll_Nm = std::sqrt(roll2);
  for (int k = 0; k < cfg_.n_onset_directions; ++k) {
    const OnsetDirection& d = cfg_.onset_direction[static_cast<std::size_t>(k)];
    double proj = 0;
    for (int c = 0; c < n; ++c) proj += d.w[c] * rs.change_Nm[c];
    rs.direction_Nm[static_cast<std::size_t>(k)] = std::abs(proj);
    if (d.onset_Nm > 0 && std::abs(proj) > d.onset_Nm) rs.direction_over = true;
  }
}

void PushEstimator::check_inputs(const SensorFrame& in, int64_t t_ns, Estimate& out) {
  out.flags &= ~(kCurrentFlags | kImuFlags);
  const CurrentCounts& c = in.current;
  if ((c.flags & kSampleMissing) != 0) {
    out.flags |= kEstCurrentMissing;
  } else {
    const double age_s = static_cast<double>(t_ns - c.t_rx_ns) * 1e-9;
    if ((c.flags & kSampleStale) != 0 || age_s > cfg_.max_current_age_s)
      out.flags |= kEstCurrentStale;
    if ((c.flags & (kSampleCorrupt | kSampleOutOfRange)) != 0 ||
        c.n_channels < cfg_.current.n_channels)
      out.flags |= kEstCurrentCorrupt;
    for (int k = 0; k < cfg_.current.n_channels && k < c.n_channels; ++k)
      if (c.counts[k] > cfg_.current.cal[k].max_counts()) out.flags |= kEstCurrentCorrupt;
  }
  const ImuReading& m = in.imu;
  if ((m.flags & kSampleMissing) != 0) {
    out.flags |= kEstImuMissing;
  } else {
    const double age_s = static_cast<double>(t_ns - m.t_rx_ns) * 1e-9;
    if ((m.flags & kSampleStale) != 0 || age_s > cfg_.max_imu_age_s) out.flags |= kEstImuStale;
    if ((m.flags & (kSampleCorrupt | kSampleOutOfRange)) != 0 || !finite3(m.gyro_radps) ||
        !finite3(m.accel_mps2))
      out.flags |= kEstImuCorrupt;
  }
}

void PushEstimator::update_imu(const SensorFrame& in, double dt_s, Estimate& out) {
  if ((out.flags & kImuFlags) != 0) return;
  ImuState& s = st_.imu;
  const ImuReading imu = imu_in_link_frame(cfg_, in.imu);
  const std::array<double, 3>& g = imu.gyro_radps;
  const std::array<double, 3>& a = imu.accel_mps2;
  // The gyro's bias and the standing specific force are learned with the current baseline.
  if (!base_i_.learned()) {
    for (int k = 0; k < 3; ++k) {
      s.gyro_sum[k] += g[k];
      s.accel_sum[k] += a[k];
    }
    ++s.samples;
    const double n = static_cast<double>(s.samples);
    for (int k = 0; k < 3; ++k) {
      s.gyro_bias[k] = s.gyro_sum[k] / n;
      s.accel_ref[k] = s.accel_sum[k] / n;
    }
    s.ref_learned = true;
  }
  const int yaw_axis = 3 - cfg_.pitch_axis - cfg_.roll_axis;
  s.pitch_rate = cfg_.pitch_sign * (g[cfg_.pitch_axis] - s.gyro_bias[cfg_.pitch_axis]);
  s.roll_rate = cfg_.roll_sign * (g[cfg_.roll_axis] - s.gyro_bias[cfg_.roll_axis]);
  s.yaw_rate = g[yaw_axis] - s.gyro_bias[yaw_axis];
  // Tilt from a specific force (x forward, z up): pitching forward tips gravity towards −x.
  // tilt_roll is positive towards the robot's left, a turn about −x (the sense of coronal_dir
  // and of the gyro term below): tipping left tips gravity towards −y.
  const int fwd_axis = cfg_.roll_axis == 0 ? 0 : 1, left_axis = 1 - fwd_axis;
  const auto tilt_of = [&](const std::array<double, 3>& f, double& pitch_rad, double& roll_rad) {
    const double fx = cfg_.pitch_sign * f[fwd_axis];
    const double fy = cfg_.roll_sign * f[left_axis];
    pitch_rad = std::atan2(-fx, f[yaw_axis]);
    roll_rad = std::atan2(-fy, f[yaw_axis]);
  };
  double pitch_acc = 0, roll_acc = 0;
  tilt_of(a, pitch_acc, roll_acc);
  if (!base_i_.learned()) {
    // While standing still at start-up the tilt is the mean specific force's: one odd first
    // sample (a chip's filter starting up) must not take the filter seconds to forget.
    tilt_of(s.accel_ref, s.tilt_pitch, s.tilt_roll);
    s.ref_pitch = s.tilt_pitch;
    s.ref_roll = s.tilt_roll;
    s.tilt_primed = true;
  } else if (!s.tilt_primed) {
    s.tilt_pitch = pitch_acc;
    s.tilt_roll = roll_acc;
    s.tilt_primed = true;
  } else {
    const double k = dt_s / (cfg_.tilt_tau_s + dt_s);
    s.tilt_pitch += s.pitch_rate * dt_s;
    s.tilt_roll -= s.roll_rate * dt_s;  // positive roll rate (about +x) tips the top to −y
    s.tilt_pitch += k * (pitch_acc - s.tilt_pitch);
    s.tilt_roll += k * (roll_acc - s.tilt_roll);
  }
  out.pitch_rate_radps = s.pitch_rate;
  out.roll_rate_radps = s.roll_rate;
  out.tilt_pitch_rad = s.tilt_pitch;
  out.tilt_roll_rad = s.tilt_roll;
  out.accel_fwd_mps2 = cfg_.pitch_sign * (a[fwd_axis] - s.accel_ref[fwd_axis]);
  out.accel_left_mps2 = cfg_.roll_sign * (a[left_axis] - s.accel_ref[left_axis]);
}

void PushEstimator::update_gravity(const SensorFrame& in, const JointCommand& last_cmd,
                                   double dt_s, Estimate& out) {
  TorqueState& ts = st_.torque;
  const int nq = model_->nq();
  const bool own_motion = cfg_.own_motion.enabled;
  if (last_cmd.n_joints == nq) {
    for (int j = 0; j < nq; ++j) st_.cmd_rad[j] = last_cmd.q_rad[j];
    st_.have_cmd = true;
  }
  MotionState& ms = st_.motion;
  if (own_motion) {
    // The command as the servos track it: two lags in series (OwnMotionConfig). Always from
    // the command, even when the driver measures the angles: the measured ones also move with
    // the push, and what is subtracted must be the robot's own motion only.
    if (!ms.primed)
      for (int j = 0; j < nq; ++j) ms.lag_rad[j] = ms.q_rad[j] = ts.q_rad[j];
    if (last_cmd.n_joints == nq) {
      const auto gain = [dt_s](double tau_s) {
        return tau_s > 0 && dt_s > 0 ? 1.0 - std::exp(-dt_s / tau_s) : 1.0;
      };
      const double a1 = ms.primed ? gain(cfg_.own_motion.tracking_lag_s) : 1.0;
      const double a2 = ms.primed ? gain(cfg_.own_motion.mechanical_lag_s) : 1.0;
      for (int j = 0; j < nq; ++j) {
        ms.lag_rad[j] += a1 * (last_cmd.q_rad[j] - ms.lag_rad[j]);
        const double q = ms.q_rad[j] + a2 * (ms.lag_rad[j] - ms.q_rad[j]);
        ms.dq_radps[j] = ms.primed && dt_s > 0 ? (q - ms.q_rad[j]) / dt_s : 0.0;
        ms.q_rad[j] = q;
      }
      ms.primed = true;
    }
  }
  if (in.joints.flags == 0 && in.joints.n_joints == nq) {
    for (int j = 0; j < nq; ++j) ts.q_rad[j] = in.joints.q_rad[j];
  } else if (last_cmd.n_joints == nq) {
    for (int j = 0; j < nq; ++j) ts.q_rad[j] = own_motion ? ms.q_rad[j] : last_cmd.q_rad[j];
  }  // else: keep the standing pose set at init
  // R_WP from the tilt (yaw does not matter for gravity). The IMU sits on the torso, above the
  // waist's yaw joint only, so its tilt is the pelvis's.
  // tilt_roll is about −x (positive left), the rotation about +x is its negative.
  const Eigen::Matrix3d R_WP = (Eigen::AngleAxisd(st_.imu.tilt_pitch, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-st_.imu.tilt_roll, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  model::gravity_torque(*model_, data_, std::span<const double>(ts.q_rad.data(), nq), R_WP,
                        model::Support::kDoubleByCom, std::span<double>(ts.tau_g_Nm.data(), nq));
  out.n_joints = static_cast<uint16_t>(nq);
  for (int j = 0; j < nq; ++j) out.tau_gravity_Nm[j] = ts.tau_g_Nm[j];
  out.load_share_left = data_.load_share[model::kLeft];
  const double share = data_.load_share[model::kLeft];
  if (own_motion) {
    const Eigen::Matrix3d R_ref =
        (Eigen::AngleAxisd(st_.imu.ref_pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(-st_.imu.ref_roll, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    model::gravity_torque(*model_, data_, std::span<const double>(ms.q_rad.data(), nq), R_ref,
                          model::Support::kDoubleByCom,
                          std::span<double>(ms.tau_ref_Nm.data(), nq));
    update_own_motion(dt_s);
  }
  if (share > cfg_.off_centre_share || 1.0 - share > cfg_.off_centre_share)
    out.flags |= kEstOffCentre;
  else
    out.flags &= ~kEstOffCentre;
}

void PushEstimator::update_own_motion(double dt_s) {
  // What the servos draw to hold and move the predicted pose: gravity (just computed on it) and
  // the torque that accelerates the links, plus the motor's no-load current while it turns;
  // low-passed as each measured current is, so that like is subtracted from like.
  MotionState& ms = st_.motion;
  const int nq = model_->nq();
  for (int j = 0; j < nq; ++j) ms.tau_Nm[j] = 0.0;
  inertial_.step(*model_, data_, dt_s, std::span<double>(ms.tau_Nm.data(), nq));
  const OwnMotionConfig& om = cfg_.own_motion;
  const auto gain = [dt_s](double tau_s) {
    return tau_s > 0 && dt_s > 0 ? 1.0 - std::exp(-dt_s / tau_s) : 1.0;
  };
  for (int c = 0; c < cfg_.current.n_channels; ++c) {
    const ChannelCalibration& cal = cfg_.current.cal[c];
    const int j = cfg_.channel_joint[c];
    const double turning = std::min(1.0, std::abs(ms.dq_radps[j]) / om.noload_full_speed_radps);
    const double noload_Nm = cal.torque_constant_Nm_per_A * om.noload_A * turning;
    const double effort_Nm =
        std::min(om.max_torque_Nm, std::abs(st_.torque.tau_g_Nm[j] + ms.tau_Nm[j])) + noload_Nm;
    const double effort_ref_Nm =
        std::min(om.max_torque_Nm, std::abs(ms.tau_ref_Nm[j] + ms.tau_Nm[j])) + noload_Nm;
    ms.effort_Nm[c] = effort_Nm;
    const double fast_tau_s =
        cfg_.current.undo_filter_lag ? cfg_.current.lag_smoothing_s : cal.filter_tau_s;
    const bool first = !ms.filters_primed;
    ms.fast_Nm[c] += (first ? 1.0 : gain(fast_tau_s)) * (effort_Nm - ms.fast_Nm[c]);
    ms.rc_Nm[c] += (first ? 1.0 : gain(cal.filter_tau_s)) * (effort_ref_Nm - ms.rc_Nm[c]);
  }
  ms.filters_primed = true;
}

void PushEstimator::update_currents(Estimate& out) {
  TorqueState& ts = st_.torque;
  const CurrentReading& reading = st_.reading;
  const int n = cfg_.current.n_channels;
  out.n_channels = static_cast<uint16_t>(n);
  out.saturated_mask = reading.saturated_mask;
  if (reading.saturated_mask != 0)
    out.flags |= kEstSaturated;
  else
    out.flags &= ~kEstSaturated;
  for (int c = 0; c < n; ++c) {
    const ChannelCalibration& cal = cfg_.current.cal[c];
    const int j = cfg_.channel_joint[c];
    const double tau = cal.torque_Nm(reading.i_A[c]);
    // What the current carries beyond the model's prediction: gravity alone, or with own_motion
    // everything the commanded motion draws.
    ts.r_Nm[c] = tau - (cfg_.own_motion.enabled ? st_.motion.fast_Nm[c] : std::abs(ts.tau_g_Nm[j]));
    ts.ext_Nm[c] = base_r_.learned() ? std::abs(ts.r_Nm[c] - base_r_.mean(c)) : 0.0;
    out.current_A[c] = reading.i_A[c];
    out.delta_current_A[c] = base_i_.learned() ? reading.i_A[c] - base_i_.mean(c) : 0.0;
  }
  for (int j = 0; j < kMaxJoints; ++j) out.tau_ext_Nm[j] = 0.0;
  for (int c = 0; c < n; ++c) out.tau_ext_Nm[cfg_.channel_joint[c]] = ts.ext_Nm[c];
}

void PushEstimator::update_fall(double dt_s, Estimate& out) {
  // Fall: tilted far or turning fast. Latched until upright and still for a while.
  const double tilt = std::hypot(st_.imu.tilt_pitch, st_.imu.tilt_roll);
  const double rate = std::hypot(st_.imu.pitch_rate, st_.imu.roll_rate);
  if ((out.flags & kImuFlags) == 0) st_.fall.step(cfg_, tilt, rate, dt_s);
  if (st_.fall.fallen)
    out.flags |= kEstFallen;
  else
    out.flags &= ~kEstFallen;
}

void PushEstimator::update_baselines(int64_t t_ns, const Estimate& out) {
  // Learned at start-up, then tracked while nothing happens.
  const double rate = std::hypot(st_.imu.pitch_rate, st_.imu.roll_rate);
  const bool quiet = st_.push.phase == Phase::kIdle && !st_.fall.fallen &&
                     st_.sums.total_Nm < cfg_.end_Nm && (out.flags & kImuFlags) == 0 &&
                     rate < kDirDeadband_radps;
  const CurrentReading& reading = st_.reading;
  const uint32_t skip = reading.saturated_mask;
  base_i_.update(reading.i_A, t_ns, quiet, skip);
  base_raw_.update(reading.raw_A, t_ns, quiet, skip);
  base_r_.update(st_.torque.r_Nm, t_ns, quiet, skip);
}

void PushEstimator::restart_relearn_window() {
  RelearnState& rs = st_.relearn;
  rs.window_s = 0;
  rs.n = {};
  for (auto& half : rs.r_sum) half.fill(0.0);
  rs.i_sum.fill(0.0);
  rs.raw_sum.fill(0.0);
}

void PushEstimator::update_relearn(int64_t t_ns, const Estimate& out) {
  // The standing baseline learned again once the robot stands somewhere new (docs/estimation.md,
  // "A new stance"; BaselineRelearnConfig says the rule and why).
  const BaselineRelearnConfig& rc = cfg_.relearn;
  RelearnState& rs = st_.relearn;
  const double dt_s = rs.last_t_ns > 0 ? static_cast<double>(t_ns - rs.last_t_ns) * 1e-9 : 0.0;
  rs.last_t_ns = t_ns;
  if (!rc.enabled || !base_r_.learned() || !st_.have_cmd) return;
  const int n = cfg_.current.n_channels;
  if (!rs.pose_set) {
    rs.pose_rad = st_.cmd_rad;
    rs.pose_set = true;
  }
  // How far the legs' command is from the pose the baseline was learned in.
  double off_rad = 0;
  for (int c = 0; c < n; ++c) {
    if (c == cfg_.waist_channel) continue;
    const int j = cfg_.channel_joint[c];
    off_rad = std::max(off_rad, std::abs(st_.cmd_rad[j] - rs.pose_rad[j]));
  }
  if (off_rad > rc.after_move_rad) rs.moved = true;
  // Still is the body at rest, not the onset statistic below its thresholds: after a lunge and
  // its return the servos settle about their new position for up to a second, and the ramp
  // fit's change stays far above its quiet-standing threshold while the gyro is at rest. What
  // the onset statistic would refuse, a push growing or leant on, the window's steady halves
  // and the max_shift_Nm bound refuse; a new push's onset opens a window and restarts the wait.
  const bool still = rs.moved && off_rad <= rc.at_pose_rad && st_.push.phase != Phase::kWindow &&
                     !st_.fall.fallen && (out.flags & kImuFlags) == 0 &&
                     st_.reading.saturated_mask == 0 &&
                     std::hypot(st_.imu.pitch_rate, st_.imu.roll_rate) < rc.still_radps;
  if (!still) {
    rs.still_s = 0;
    restart_relearn_window();
    return;
  }
  rs.still_s += dt_s;
  if (rs.still_s < rc.still_s) return;
  const int half = rs.window_s < 0.5 * rc.learn_s ? 0 : 1;
  const CurrentReading& reading = st_.reading;
  for (int c = 0; c < n; ++c) {
    rs.r_sum[half][c] += st_.torque.r_Nm[c];
    rs.i_sum[c] += reading.i_A[c];
    rs.raw_sum[c] += reading.raw_A[c];
  }
  ++rs.n[half];
  rs.window_s += dt_s;
  if (rs.window_s < rc.learn_s || rs.n[0] == 0 || rs.n[1] == 0) return;
  // Steady: the two halves agree (a slow push grows between them). Bounded: no channel moves
  // further than max_shift_Nm (what a re-seated stance does; more is a push leant on the robot).
  std::array<double, kMaxCurrentChannels> r{}, i{}, raw{};
  const double n_all = static_cast<double>(rs.n[0] + rs.n[1]);
  bool ok = true;
  double shift_Nm = 0;
  for (int c = 0; c < n; ++c) {
    const double m0 = rs.r_sum[0][c] / static_cast<double>(rs.n[0]);
    const double m1 = rs.r_sum[1][c] / static_cast<double>(rs.n[1]);
    r[c] = (rs.r_sum[0][c] + rs.r_sum[1][c]) / n_all;
    i[c] = rs.i_sum[c] / n_all;
    raw[c] = rs.raw_sum[c] / n_all;
    shift_Nm = std::max(shift_Nm, std::abs(r[c] - base_r_.mean(c)));
    ok = ok && std::abs(m1 - m0) <= rc.steady_Nm;
  }
  ok = ok && shift_Nm <= rc.max_shift_Nm;
  restart_relearn_window();
  if (!ok) {
    ++rs.refused;
    return;
  }
  base_r_.relearn(r);
  base_i_.relearn(i);
  base_raw_.relearn(raw);
  st_.sums.floor_primed = false;  // the lead-lag's floor is over the old baseline
  rs.shift_Nm = shift_Nm;
  rs.moved = false;
  rs.still_s = 0;
  ++rs.done;
}

void PushEstimator::write_outputs(Estimate& out) const {
  const PushState& p = st_.push;
  if (base_r_.learned() && st_.imu.ref_learned)
    out.flags &= ~kEstBaselineLearning;
  else
    out.flags |= kEstBaselineLearning;
  out.baseline_learnings =
      base_r_.learned() ? 1u + static_cast<uint32_t>(st_.relearn.done) : 0u;
  // Direction: from the push's window once classified, else the instantaneous rates.
  const bool retracted = p.slip || p.withdrawn;
  if (p.phase == Phase::kActive && !retracted) {
    out.sagittal_dir = p.held.sagittal_dir;
    out.coronal_dir = p.held.coronal_dir;
  } else {
    out.sagittal_dir = sign_of(st_.imu.pitch_rate, kDirDeadband_radps);
    out.coronal_dir = static_cast<int8_t>(-sign_of(st_.imu.roll_rate, kDirDeadband_radps));
  }
  out.region = p.held.region;
  out.magnitude = p.held.magnitude;
  out.push_Nm = p.held.push_Nm;
  out.push_active = p.phase != Phase::kIdle && !retracted;
  out.push_onset_ns = p.onset_ns;
  if (p.slip)
    out.flags |= kEstFootSlip;
  else
    out.flags &= ~kEstFootSlip;
  if (p.withdrawn)
    out.flags |= kEstWithdrawn;
  else
    out.flags &= ~kEstWithdrawn;
}

void PushEstimator::step(const SensorFrame& in, const JointCommand& last_cmd, int64_t t_ns,
                         Estimate& out) {
  out.t_ns = t_ns;
  out.push_onset = false;
  st_.push.classified = false;
  const double dt_s = st_.started ? static_cast<double>(t_ns - st_.last_t_ns) * 1e-9 : 0.0;
  st_.started = true;
  st_.last_t_ns = t_ns;
  check_inputs(in, t_ns, out);
  update_imu(in, dt_s, out);
  update_gravity(in, last_cmd, dt_s, out);
  if ((out.flags & kCurrentFlags) == 0)
    conv_.step(in.current, st_.reading);
  else
    st_.reading.fresh = false;
  const bool fresh = st_.reading.fresh;
  if (fresh) update_currents(out);
  update_fall(dt_s, out);
  if (fresh) {
    detect(t_ns, dt_s, out);
    update_baselines(t_ns, out);
    update_relearn(t_ns, out);
  }
  write_outputs(out);
}

void PushEstimator::update_sums(double dt_s, Estimate& out) {
  SumState& s = st_.sums;
  const CurrentReading& reading = st_.reading;
  const std::array<double, kMaxCurrentChannels>& ext = st_.torque.ext_Nm;
  const int n = cfg_.current.n_channels;
  double sag = 0, cor = 0, total = 0, sag_counts = 0, cor_counts = 0;
  for (int c = 0; c < n; ++c) {
    const uint32_t bit = 1u << c;
    const ChannelCalibration& cal = cfg_.current.cal[c];
    const double counts_over =
        base_raw_.learned() ? cal.counts_of_change(reading.raw_A[c] - base_raw_.mean(c)) : 0.0;
    if ((cfg_.sagittal_mask & bit) != 0) {
      sag += ext[c];
      sag_counts += counts_over;
    }
    if ((cfg_.coronal_mask & bit) != 0) {
      cor += ext[c];
      cor_counts += counts_over;
    }
    if (c != cfg_.waist_channel) total += ext[c];
  }
  // The thesis's three numbers a cycle, per plane (docs/method.md §5.2).
  out.sagittal_counts_prev = out.sagittal_counts;
  out.coronal_counts_prev = out.coronal_counts;
  out.sagittal_counts = sag_counts;
  out.coronal_counts = cor_counts;
  out.sagittal_counts_dif = sag_counts - out.sagittal_counts_prev;
  out.coronal_counts_dif = cor_counts - out.coronal_counts_prev;
  if (s.have_prev && dt_s > 0) {
    const double a = 1.0 - std::exp(-dt_s / cfg_.rate_smoothing_s);
    s.sag_rate += a * ((sag - s.sag_prev_Nm) / dt_s - s.sag_rate);
    s.cor_rate += a * ((cor - s.cor_prev_Nm) / dt_s - s.cor_rate);
    s.total_rate += a * ((total - s.total_prev_Nm) / dt_s - s.total_rate);
  }
  s.have_prev = true;
  s.sag_prev_Nm = sag;
  s.cor_prev_Nm = cor;
  s.total_prev_Nm = total;
  // The lead-lag statistic is the sum over its quiet floor: the magnitude of zero-mean noise is
  // not zero-mean, and with the lag undone the floor is a visible fraction of the threshold.
  if (base_r_.learned()) {
    if (!s.floor_primed) {
      s.floor_Nm = total;
      s.floor_primed = true;
      s.floor_n = 1;
    } else if (st_.push.phase == Phase::kIdle && total - s.floor_Nm < cfg_.end_Nm && dt_s > 0) {
      // A running mean at first (one noisy first sample must not set the floor for seconds),
      // then the exponential average.
      ++s.floor_n;
      const double w =
          std::max(1.0 / static_cast<double>(s.floor_n), 1.0 - std::exp(-dt_s / kFloorTau_s));
      s.floor_Nm += w * (total - s.floor_Nm);
    }
  }
  s.total_Nm = total - s.floor_Nm;
  s.total_smooth_Nm += (dt_s > 0 ? 1.0 - std::exp(-dt_s / kEndSmoothing_s) : 1.0) *
                       (s.total_Nm - s.total_smooth_Nm);
  out.sagittal_Nm = sag;
  out.coronal_Nm = cor;
  out.sagittal_rate_Nmps = s.sag_rate;
  out.coronal_rate_Nmps = s.cor_rate;
}

bool PushEstimator::onset_statistic_below() const {
  return cfg_.onset_detector == OnsetDetector::kRampFit
             ? st_.ramp.pitch_Nm <= cfg_.onset_Nm && st_.ramp.roll_Nm <= cfg_.onset_roll_Nm &&
                   !st_.ramp.direction_over
             : st_.sums.total_Nm <= cfg_.onset_Nm;
}

bool PushEstimator::onset_seen(const Estimate& out) const {
  const bool can_detect = base_r_.learned() && st_.sums.floor_primed && !st_.fall.fallen &&
                          (out.flags & kImuFlags) == 0;
  if (!can_detect) return false;
  if (cfg_.onset_detector == OnsetDetector::kRampFit)
    return st_.ramp.pitch_Nm > cfg_.onset_Nm || st_.ramp.roll_Nm > cfg_.onset_roll_Nm ||
           st_.ramp.direction_over;
  return st_.sums.total_Nm > cfg_.onset_Nm && st_.sums.total_rate > cfg_.onset_rate_Nmps;
}

void PushEstimator::start_push(int64_t t_ns, Estimate& out) {
  PushState& p = st_.push;
  p.above = 0;
  p.phase = Phase::kWindow;
  p.onset_ns = t_ns;
  out.push_onset = true;
  p.feat = {};
  p.feat.n_channels = cfg_.current.n_channels;
  p.active_s = p.quiet_s = 0;
  p.slip = p.withdrawn = false;
  p.held.region = PushRegion::kNone;
  p.held.magnitude = MagnitudeClass::kNone;
  p.held.push_Nm = 0;
  p.cmd_onset_rad = st_.cmd_rad;
}

void PushEstimator::accumulate_window(int64_t t_ns, double dt_s) {
  PushFeatures& f = st_.push.feat;
  const TorqueState& ts = st_.torque;
  const ImuState& imu = st_.imu;
  const int n = cfg_.current.n_channels;
  double ank_sag = 0, ank_cor = 0;
  for (const auto& leg : cfg_.leg_channel) {
    if (leg[kAnklePitch] >= 0) ank_sag += ts.ext_Nm[leg[kAnklePitch]];
    if (leg[kAnkleRoll] >= 0) ank_cor += ts.ext_Nm[leg[kAnkleRoll]];
  }
  double leg_sum = 0;
  for (int c = 0; c < n; ++c) {
    if (ts.ext_Nm[c] > f.peak_Nm[c]) {
      f.peak_Nm[c] = ts.ext_Nm[c];
      f.peak_signed_Nm[c] = ts.r_Nm[c] - base_r_.mean(c);
    }
    if (c != cfg_.waist_channel) leg_sum += f.peak_Nm[c];
  }
  f.leg_sum_Nm = leg_sum;
  // The peak of the combined ankle sum, kept as its two components at that moment.
  if (std::hypot(ank_sag, ank_cor) > std::hypot(f.ankle_sagittal_Nm, f.ankle_coronal_Nm)) {
    f.ankle_sagittal_Nm = ank_sag;
    f.ankle_coronal_Nm = ank_cor;
  }
  f.pitch_int_rad += imu.pitch_rate * dt_s;
  f.roll_int_rad += imu.roll_rate * dt_s;
  f.yaw_int_rad += imu.yaw_rate * dt_s;
  // The time course, by segment of the window.
  const double since_s = static_cast<double>(t_ns - st_.push.onset_ns) * 1e-9;
  const int q =
      std::clamp(static_cast<int>(since_s / std::max(1e-6, cfg_.classify_s) * kFeatureSegments),
                 0, kFeatureSegments - 1);
  for (int c = 0; c < n; ++c) f.seg_sum_Nm[q][c] += ts.r_Nm[c] - base_r_.mean(c);
  ++f.seg_n[q];
  f.seg_gyro_rad[q][0] += imu.pitch_rate * dt_s;
  f.seg_gyro_rad[q][1] += imu.roll_rate * dt_s;
  f.seg_gyro_rad[q][2] += imu.yaw_rate * dt_s;
  f.gyro_peak_radps = std::max(f.gyro_peak_radps, std::hypot(imu.pitch_rate, imu.roll_rate));
  if (st_.reading.saturated_mask != 0) f.saturated = true;
  if (st_.have_cmd) {
    double move = 0;
    for (int c = 0; c < n; ++c) {
      if (c == cfg_.waist_channel) continue;
      const int j = cfg_.channel_joint[c];
      move += std::abs(st_.cmd_rad[j] - st_.push.cmd_onset_rad[j]);
    }
    f.cmd_move_rad = std::max(f.cmd_move_rad, move);
  }
}

void PushEstimator::track_end(double dt_s) {
  PushState& p = st_.push;
  p.quiet_s = st_.sums.total_smooth_Nm < cfg_.end_Nm ? p.quiet_s + dt_s : 0.0;
  if (p.quiet_s >= cfg_.end_s || p.active_s > kMaxActive_s) {
    p.phase = Phase::kIdle;
    p.slip = p.withdrawn = false;
  }
}

void PushEstimator::detect(int64_t t_ns, double dt_s, Estimate& out) {
  update_sums(dt_s, out);
  update_ramp_fit();
  PushState& p = st_.push;
  // The rebound of the last kept push is over once the body has been still, and the onset
  // statistic below its threshold, for settled_s: after a push the currents keep moving (the
  // sway, the servos' play taking up load again) for about a second while the gyro is quiet.
  const bool still =
      onset_statistic_below() && std::hypot(st_.imu.pitch_rate, st_.imu.roll_rate) < cfg_.settled_radps;
  p.still_s = still ? p.still_s + dt_s : 0.0;
  if (p.still_s >= cfg_.settled_s ||
      static_cast<double>(t_ns - p.last_kept_onset_ns) * 1e-9 > cfg_.rebound_max_s)
    p.settled = true;
  if (p.phase == Phase::kIdle) {
    p.above = onset_seen(out) ? p.above + 1 : 0;
    if (p.above >= cfg_.onset_samples) start_push(t_ns, out);
    return;
  }
  p.active_s += dt_s;
  if (p.phase == Phase::kWindow) {
    accumulate_window(t_ns, dt_s);
    if (static_cast<double>(t_ns - p.onset_ns) * 1e-9 >= cfg_.classify_s) {
      classify();
      p.phase = Phase::kActive;
    }
  } else {
    track_end(dt_s);
  }
  if (st_.fall.fallen) {
    p.phase = Phase::kIdle;
    p.slip = p.withdrawn = false;
  }
}

bool PushEstimator::foot_slipped() const {
  // A foot that slipped sideways: one leg's roll channels spike, the other leg and the sagittal
  // joints stay quiet, and the body does not turn (docs/method.md §7.4, thesis §13.5.8).
  const PushFeatures& f = st_.push.feat;
  double roll_leg[2] = {0, 0}, sag_all = 0;
  for (int leg = 0; leg < 2; ++leg) {
    for (LegRole role : kRollRoles) {
      const int c = cfg_.leg_channel[leg][role];
      if (c >= 0) roll_leg[leg] += f.peak_Nm[c];
    }
    for (LegRole role : kPitchRoles) {
      const int c = cfg_.leg_channel[leg][role];
      if (c >= 0) sag_all += f.peak_Nm[c];
    }
  }
  const double big = std::max(roll_leg[0], roll_leg[1]), small = std::min(roll_leg[0], roll_leg[1]);
  return big > cfg_.slip_roll_Nm && big > 3.0 * small && sag_all < 0.5 * big &&
         f.gyro_peak_radps < cfg_.slip_gyro_radps;
}

void PushEstimator::classify() {
  PushState& p = st_.push;
  const PushFeatures& f = p.feat;
  p.classified = true;
  p.rule_region = classify_by_rules(cfg_, f);
  p.lda_region = classify_by_lda(cfg_.trained, f);
  p.slip = foot_slipped();
  const PushRegion r = p.slip                                  ? PushRegion::kNone
                       : cfg_.classifier == ClassifierKind::kRules ? p.rule_region
                                                                   : p.lda_region;
  p.held.region = r;
  p.held.sagittal_dir = sign_of(f.pitch_int_rad, 1e-4);
  p.held.coronal_dir = static_cast<int8_t>(-sign_of(f.roll_int_rad, 1e-4));
  const int ri = static_cast<int>(r);
  if (ri >= 1 && ri <= 10) {
    // Per region, linear in the window's peaks and time course, the controller's own regression
    // when the trained file has one (TrainedParams::magnitude_for).
    const std::array<double, kMagnitudeInputs>& m = magnitude_[static_cast<std::size_t>(ri - 1)];
    std::array<double, kMagnitudeInputs> u{};
    f.magnitude_inputs(cfg_.waist_channel, u);
    double est = 0;
    for (std::size_t k = 0; k < kMagnitudeInputs; ++k) est += m[k] * u[k];
    p.held.push_Nm = std::max(0.0, est);
  } else {
    p.held.push_Nm = ankle_sum_peak_Nm();
  }
  // Not a push: a slip, an event no larger than what the detector calls one, or one no larger
  // than the push before it while the body still sways from that (its rebound, the answer to
  // it); all are retracted, and marked.
  p.withdrawn = !p.slip && p.held.push_Nm <= cfg_.onset_Nm;
  // The body's rebound: before it is still again, an event no larger than the push before it.
  if (!p.slip && !p.settled && p.held.push_Nm <= cfg_.rebound_fraction * p.last_kept_Nm)
    p.withdrawn = true;
  if (!p.slip && !p.withdrawn) {
    p.settled = false;
    p.still_s = 0;
    p.last_kept_Nm = p.held.push_Nm;
    p.last_kept_onset_ns = p.onset_ns;
  }
  if (p.withdrawn) p.held.region = PushRegion::kNone;
  if (p.slip || p.withdrawn) p.held.push_Nm = 0.0;
  p.held.magnitude =
      p.slip || p.withdrawn ? MagnitudeClass::kNone : magnitude_class(cfg_, p.held.push_Nm);
}

}  // namespace poise::est
