#include "estimators/push/imu_only_detector.hpp"

#include <algorithm>
#include <cmath>

#include "estimators/model/gravity.hpp"
#include "estimators/model/kinematics.hpp"
#include "estimators/model/robot_data.hpp"

namespace poise::est {

namespace {
constexpr uint32_t kCurrentFlags = kEstCurrentMissing | kEstCurrentStale | kEstCurrentCorrupt;
}  // namespace

ImuTorqueModel imu_torque_model(const model::RobotModel& m) {
  model::RobotData d = model::make_robot_data(m);
  model::forward_kinematics(m, d, m.standing());
  model::center_of_mass(m, d);
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  for (const model::Leg& leg : m.legs)
    pivot += 0.5 * (d.X_PL[static_cast<std::size_t>(leg.foot)] * leg.p_F_sole);
  ImuTorqueModel b;
  double mass = 0;
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    const model::Link& l = m.links[i];
    const model::Pose& X = d.X_PL[i];
    const Eigen::Vector3d c = X * l.com_L - pivot;
    const Eigen::Matrix3d I_P = X.R * l.inertia_L * X.R.transpose();
    b.I_pitch_kgm2 += l.mass_kg * (c.x() * c.x() + c.z() * c.z()) + I_P(1, 1);
    b.I_roll_kgm2 += l.mass_kg * (c.y() * c.y() + c.z() * c.z()) + I_P(0, 0);
    mass += l.mass_kg;
  }
  b.mgh_Nm = mass * model::kGravity_m_s2 * (d.p_P_com.z() - pivot.z());
  return b;
}

void ImuOnlyDetector::init(const EstimatorConfig& cfg, const ImuTorqueModel& body) {
  cfg_ = cfg;
  body_ = body;
  started_ = learned_ = active_ = in_window_ = classified_ = false;
  tilt_primed_ = rates_primed_ = false;
  t_start_ns_ = onset_ns_ = last_t_ns_ = last_fresh_ns_ = 0;
  last_rx_ns_ = -1;
  gyro_sum_ = accel_sum_ = gyro_bias_ = accel_ref_ = {};
  n_ = 0;
  above_ = 0;
  below_s_ = ratio_ = quiet_peak_ = 0;
  tilt_pitch_ = tilt_roll_ = ref_pitch_ = ref_roll_ = 0;
  rate_prev_ = alpha_ = tau_ = mag_prev_ = mag_rate_ = peak_Nm_ = {};
  push_Nm_ = 0;
  magnitude_ = MagnitudeClass::kNone;
  height_ = {};
  region_ = PushRegion::kNone;
  fall_ = {};
  last_ = Estimate{};
}

void ImuOnlyDetector::step(const SensorFrame& in, const JointCommand& /*last_cmd*/, int64_t t_ns,
                           Estimate& out) {
  out = last_;
  update(in, t_ns, out);
  last_ = out;
}

void ImuOnlyDetector::update(const SensorFrame& in, int64_t t_ns, Estimate& out) {
  out.t_ns = t_ns;
  out.push_onset = false;
  classified_ = false;
  out.flags &= ~(kEstImuMissing | kEstImuStale | kEstImuCorrupt | kCurrentFlags);
  out.n_channels = 0;
  const ImuReading m = imu_in_link_frame(cfg_, in.imu);
  if (!started_) {
    started_ = true;
    t_start_ns_ = t_ns;
    last_t_ns_ = t_ns;
  }
  const double dt_s = static_cast<double>(t_ns - last_t_ns_) * 1e-9;
  last_t_ns_ = t_ns;
  if ((m.flags & kSampleMissing) != 0) {
    out.flags |= kEstImuMissing;
    return;
  }
  if ((m.flags & kSampleStale) != 0 ||
      static_cast<double>(t_ns - m.t_rx_ns) * 1e-9 > cfg_.max_imu_age_s)
    out.flags |= kEstImuStale;
  bool finite = true;
  for (int k = 0; k < 3; ++k)
    finite = finite && std::isfinite(m.gyro_radps[k]) && std::isfinite(m.accel_mps2[k]);
  if (!finite || (m.flags & (kSampleCorrupt | kSampleOutOfRange)) != 0) out.flags |= kEstImuCorrupt;
  if ((out.flags & (kEstImuStale | kEstImuCorrupt)) != 0) return;
  if (m.t_rx_ns == last_rx_ns_) return;  // no new sample
  last_rx_ns_ = m.t_rx_ns;
  // The time since the last fresh sample: the differenced rate's time step.
  const double dt_fresh_s = static_cast<double>(t_ns - last_fresh_ns_) * 1e-9;
  last_fresh_ns_ = t_ns;

  const int yaw_axis = 3 - cfg_.pitch_axis - cfg_.roll_axis;
  const int fwd_axis = cfg_.pitch_axis == 1 ? 0 : 1, left_axis = 1 - fwd_axis;
  // Tilt from a specific force, as the current-based estimator computes it, so both fill the
  // same fields alike: pitch positive forwards, roll positive towards the left.
  const auto tilt_of = [&](const std::array<double, 3>& f, double& pitch_rad, double& roll_rad) {
    pitch_rad = std::atan2(-cfg_.pitch_sign * f[fwd_axis], f[yaw_axis]);
    roll_rad = std::atan2(-cfg_.roll_sign * f[left_axis], f[yaw_axis]);
  };
  if (!learned_) {
    for (int k = 0; k < 3; ++k) {
      gyro_sum_[k] += m.gyro_radps[k];
      accel_sum_[k] += m.accel_mps2[k];
    }
    ++n_;
    for (int k = 0; k < 3; ++k) {
      gyro_bias_[k] = gyro_sum_[k] / static_cast<double>(n_);
      accel_ref_[k] = accel_sum_[k] / static_cast<double>(n_);
    }
    // While standing still at start-up the tilt is the mean specific force's, and the standing
    // tilt the torque's gravity term is taken against.
    tilt_of(accel_ref_, tilt_pitch_, tilt_roll_);
    ref_pitch_ = tilt_pitch_;
    ref_roll_ = tilt_roll_;
    tilt_primed_ = true;
    learned_ = static_cast<double>(t_ns - t_start_ns_) * 1e-9 >= cfg_.baseline.learn_s;
    out.flags |= kEstBaselineLearning;
    out.tilt_pitch_rad = tilt_pitch_;
    out.tilt_roll_rad = tilt_roll_;
    if (!learned_) return;
  }
  out.flags &= ~kEstBaselineLearning;
  const double pitch =
      cfg_.pitch_sign * (m.gyro_radps[cfg_.pitch_axis] - gyro_bias_[cfg_.pitch_axis]);
  const double roll = cfg_.roll_sign * (m.gyro_radps[cfg_.roll_axis] - gyro_bias_[cfg_.roll_axis]);
  const double dax = m.accel_mps2[fwd_axis] - accel_ref_[fwd_axis];
  const double day = m.accel_mps2[left_axis] - accel_ref_[left_axis];
  const double gyro_ratio = std::max(std::abs(pitch), std::abs(roll)) / cfg_.imu_gyro_radps;
  const double accel_ratio = std::hypot(dax, day) / cfg_.imu_accel_mps2;
  ratio_ = std::max(gyro_ratio, accel_ratio);

  double pitch_acc = 0, roll_acc = 0;
  tilt_of(m.accel_mps2, pitch_acc, roll_acc);
  const double k = dt_s / (cfg_.tilt_tau_s + dt_s);
  tilt_pitch_ += pitch * dt_s + k * (pitch_acc - tilt_pitch_ - pitch * dt_s);
  tilt_roll_ += -roll * dt_s + k * (roll_acc - tilt_roll_ + roll * dt_s);
  out.pitch_rate_radps = pitch;
  out.roll_rate_radps = roll;
  out.tilt_pitch_rad = tilt_pitch_;
  out.tilt_roll_rad = tilt_roll_;
  out.accel_fwd_mps2 = cfg_.pitch_sign * dax;  // the same senses as the tilt's
  out.accel_left_mps2 = cfg_.roll_sign * day;

  // The push's torque about the feet per plane, in the tilt's senses (forwards, left): what
  // turns the body beyond what gravity turns it by.
  const std::array<double, 2> rate{pitch, -roll};
  const std::array<double, 2> tilt{tilt_pitch_ - ref_pitch_, tilt_roll_ - ref_roll_};
  const std::array<double, 2> inertia{body_.I_pitch_kgm2, body_.I_roll_kgm2};
  const bool can_diff = rates_primed_ && dt_fresh_s > 0;
  const double a_alpha = can_diff ? 1.0 - std::exp(-dt_fresh_s / cfg_.imu_alpha_smoothing_s) : 0;
  const double a_rate = can_diff ? 1.0 - std::exp(-dt_fresh_s / cfg_.rate_smoothing_s) : 0;
  for (int p = 0; p < 2; ++p) {
    if (can_diff) alpha_[p] += a_alpha * ((rate[p] - rate_prev_[p]) / dt_fresh_s - alpha_[p]);
    rate_prev_[p] = rate[p];
    tau_[p] = inertia[p] * alpha_[p] - body_.mgh_Nm * tilt[p];
    const double mag = std::abs(tau_[p]);
    if (can_diff) mag_rate_[p] += a_rate * ((mag - mag_prev_[p]) / dt_fresh_s - mag_rate_[p]);
    mag_prev_[p] = mag;
  }
  rates_primed_ = true;

  if (fall_.step(cfg_, std::hypot(tilt_pitch_, tilt_roll_), std::hypot(pitch, roll), dt_s))
    out.flags |= kEstFallen;
  else
    out.flags &= ~kEstFallen;

  if (!active_) {
    quiet_peak_ = std::max(quiet_peak_, ratio_);
    above_ = ratio_ > 1.0 && !fall_.fallen ? above_ + 1 : 0;
    if (above_ >= cfg_.imu_samples) {
      active_ = in_window_ = true;
      above_ = 0;
      below_s_ = 0;
      onset_ns_ = t_ns;
      peak_Nm_ = {};
      height_ = {};
      region_ = PushRegion::kNone;
      push_Nm_ = 0;
      magnitude_ = MagnitudeClass::kNone;
      out.push_onset = true;
      out.push_onset_ns = t_ns;
      out.sagittal_dir = static_cast<int8_t>(pitch > 0 ? 1 : -1);
      out.coronal_dir = static_cast<int8_t>(roll > 0 ? -1 : 1);
      if (std::abs(pitch) < 0.3 * std::abs(roll)) out.sagittal_dir = 0;
      if (std::abs(roll) < 0.3 * std::abs(pitch)) out.coronal_dir = 0;
    }
  } else {
    below_s_ = ratio_ < 0.5 ? below_s_ + dt_s : 0.0;
    if (below_s_ >= cfg_.end_s) active_ = false;  // the window still runs its course
  }
  if (in_window_) {
    for (int p = 0; p < 2; ++p) peak_Nm_[p] = std::max(peak_Nm_[p], std::abs(tau_[p]));
    const double since_s = static_cast<double>(t_ns - onset_ns_) * 1e-9;
    if (since_s < cfg_.imu_height_window_s) {
      const std::array<double, 2> accel{cfg_.pitch_sign * dax, cfg_.roll_sign * day};
      for (int p = 0; p < 2; ++p) height_[p] += accel[p] * rate[p] * dt_s;
    } else if (region_ == PushRegion::kNone && since_s - dt_s < cfg_.imu_height_window_s) {
      // Where, as far as one turning body tells: the plane that turns more; a push high on the
      // body turns the torso the way it shoves it, one low on the legs turns it against its
      // shove (policy/balance/push_height.hpp). Coronal: high is the shoulder (R9), low the
      // knee (R10). Sagittal: high is the chest (R1; a shoulder's twist is not judged); low is
      // a thigh, a shin or the pelvis, which side the IMU cannot tell (none).
      const bool coronal = peak_Nm_[1] > peak_Nm_[0];
      const double h = height_[coronal ? 1 : 0];
      region_ = coronal ? (h < 0 ? PushRegion::kR10 : PushRegion::kR9)
                        : (h < 0 ? PushRegion::kNone : PushRegion::kR1);
    }
    if (static_cast<double>(t_ns - onset_ns_) * 1e-9 >= cfg_.classify_s) {
      in_window_ = false;
      classified_ = true;
      push_Nm_ = std::hypot(peak_Nm_[0], peak_Nm_[1]);
      magnitude_ = magnitude_class(cfg_, push_Nm_);
    }
  }
  // Reported over the push's window only (classify_s from the detector's onset; the cycle that
  // classifies is its last). Before the onset the differenced gyro's noise is as large as a
  // controller's onset (0.8 N·m quiet peak at 20 ms smoothing on the simulated ITG-3200), and
  // the detector's threshold, tuned to the false-alarm margin, is what says a push is on. After
  // the window the body turns mostly by the controller's own answer, which a gyro cannot tell
  // from a push (under poise the rigid-body torque then reads 5-18 N·m for seconds after an
  // 8 N·m push, and every spike would be a new push).
  // In the plane sums' scale (imu_plane_sum_scale), the one a controller's thresholds on them
  // were set in; push_Nm stays the torque about the feet.
  const double k_sum = (in_window_ || classified_) ? cfg_.imu_plane_sum_scale : 0.0;
  out.sagittal_Nm = k_sum * std::abs(tau_[0]);
  out.coronal_Nm = k_sum * std::abs(tau_[1]);
  out.sagittal_rate_Nmps = k_sum * mag_rate_[0];
  out.coronal_rate_Nmps = k_sum * mag_rate_[1];
  out.push_active = active_;
  out.region = region_;
  out.magnitude = magnitude_;
  out.push_Nm = push_Nm_;
}

}  // namespace poise::est
