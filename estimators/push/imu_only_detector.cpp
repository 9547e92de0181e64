#include "estimators/push/imu_only_detector.hpp"

#include <algorithm>
#include <cmath>

namespace poise::est {

void ImuOnlyDetector::init(const EstimatorConfig& cfg) {
  cfg_ = cfg;
  started_ = learned_ = active_ = tilt_primed_ = false;
  t_start_ns_ = onset_ns_ = last_t_ns_ = 0;
  last_rx_ns_ = -1;
  gyro_sum_ = accel_sum_ = gyro_bias_ = accel_ref_ = {};
  n_ = 0;
  above_ = 0;
  below_s_ = ratio_ = quiet_peak_ = tilt_pitch_ = tilt_roll_ = 0;
}

void ImuOnlyDetector::step(const SensorFrame& in, const JointCommand& /*last_cmd*/, int64_t t_ns,
                           Estimate& out) {
  out.t_ns = t_ns;
  out.push_onset = false;
  out.flags &= ~(kEstImuMissing | kEstImuStale | kEstImuCorrupt);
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
    learned_ = static_cast<double>(t_ns - t_start_ns_) * 1e-9 >= cfg_.baseline.learn_s;
    out.flags |= kEstBaselineLearning;
    if (!learned_) return;
  }
  out.flags &= ~kEstBaselineLearning;
  const int yaw_axis = 3 - cfg_.pitch_axis - cfg_.roll_axis;
  const double pitch =
      cfg_.pitch_sign * (m.gyro_radps[cfg_.pitch_axis] - gyro_bias_[cfg_.pitch_axis]);
  const double roll = cfg_.roll_sign * (m.gyro_radps[cfg_.roll_axis] - gyro_bias_[cfg_.roll_axis]);
  const double dax =
      m.accel_mps2[cfg_.pitch_axis == 1 ? 0 : 1] - accel_ref_[cfg_.pitch_axis == 1 ? 0 : 1];
  const double day =
      m.accel_mps2[cfg_.pitch_axis == 1 ? 1 : 0] - accel_ref_[cfg_.pitch_axis == 1 ? 1 : 0];
  const double gyro_ratio = std::max(std::abs(pitch), std::abs(roll)) / cfg_.imu_gyro_radps;
  const double accel_ratio = std::hypot(dax, day) / cfg_.imu_accel_mps2;
  ratio_ = std::max(gyro_ratio, accel_ratio);

  // Tilt, as the current-based estimator computes it, so both fill the same fields alike.
  const double pitch_acc = std::atan2(-cfg_.pitch_sign * m.accel_mps2[cfg_.pitch_axis == 1 ? 0 : 1],
                                      m.accel_mps2[yaw_axis]);
  const double roll_acc = std::atan2(-cfg_.roll_sign * m.accel_mps2[cfg_.pitch_axis == 1 ? 1 : 0],
                                     m.accel_mps2[yaw_axis]);  // positive left, as the gyro term
  if (!tilt_primed_) {
    tilt_pitch_ = pitch_acc;
    tilt_roll_ = roll_acc;
    tilt_primed_ = true;
  } else {
    const double k = dt_s / (cfg_.tilt_tau_s + dt_s);
    tilt_pitch_ += pitch * dt_s + k * (pitch_acc - tilt_pitch_ - pitch * dt_s);
    tilt_roll_ += -roll * dt_s + k * (roll_acc - tilt_roll_ + roll * dt_s);
  }
  out.pitch_rate_radps = pitch;
  out.roll_rate_radps = roll;
  out.tilt_pitch_rad = tilt_pitch_;
  out.tilt_roll_rad = tilt_roll_;
  out.accel_fwd_mps2 = cfg_.pitch_sign * dax;  // the same senses as the tilt's
  out.accel_left_mps2 = cfg_.roll_sign * day;

  if (!active_) {
    quiet_peak_ = std::max(quiet_peak_, ratio_);
    above_ = ratio_ > 1.0 ? above_ + 1 : 0;
    if (above_ >= cfg_.imu_samples) {
      active_ = true;
      above_ = 0;
      below_s_ = 0;
      onset_ns_ = t_ns;
      out.push_onset = true;
      out.push_onset_ns = t_ns;
      out.sagittal_dir = static_cast<int8_t>(pitch > 0 ? 1 : -1);
      out.coronal_dir = static_cast<int8_t>(roll > 0 ? -1 : 1);
      if (std::abs(pitch) < 0.3 * std::abs(roll)) out.sagittal_dir = 0;
      if (std::abs(roll) < 0.3 * std::abs(pitch)) out.coronal_dir = 0;
    }
  } else {
    below_s_ = ratio_ < 0.5 ? below_s_ + dt_s : 0.0;
    if (below_s_ >= cfg_.end_s) active_ = false;
  }
  out.push_active = active_;
  out.region = PushRegion::kNone;
  out.magnitude = MagnitudeClass::kNone;
}

}  // namespace poise::est
