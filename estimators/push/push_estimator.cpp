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
constexpr double kMaxActive_s = 3.0;  // a push that never ends is ended here
constexpr double kFallUpright_s = 1.0;
constexpr double kFloorTau_s = 0.5;
constexpr double kEndSmoothing_s =
    0.03;  // the end of a push is judged on a smoothed sum          // the detection statistic's
           // quiet floor      // upright this long after a fall: not fallen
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
  data_ = model::make_robot_data(*model_);
  conv_.init(cfg_.current);
  reading_ = {};
  base_i_.init(cfg_.baseline);
  base_raw_.init(cfg_.baseline);
  base_r_.init(cfg_.baseline);
  q_rad_.fill(0.0);
  const std::vector<double>& standing = model_->standing();
  for (std::size_t j = 0; j < standing.size() && j < q_rad_.size(); ++j) q_rad_[j] = standing[j];
  tau_g_Nm_.fill(0.0);
  r_Nm_.fill(0.0);
  ext_Nm_.fill(0.0);
  gyro_sum_ = accel_sum_ = gyro_bias_ = accel_ref_ = {};
  imu_samples_ = 0;
  imu_ref_ = tilt_primed_ = false;
  pitch_rate_ = roll_rate_ = yaw_rate_ = tilt_pitch_ = tilt_roll_ = 0;
  have_sums_ = floor_primed_ = false;
  floor_n_ = 0;
  floor_Nm_ = total_smooth_Nm_ = 0;
  total_Nm_ = total_rate_ = sag_prev_Nm_ = cor_prev_Nm_ = total_prev_Nm_ = 0;
  sag_rate_ = cor_rate_ = 0;
  phase_ = Phase::kIdle;
  above_ = 0;
  onset_ns_ = last_t_ns_ = 0;
  quiet_s_ = active_s_ = window_gyro_peak_ = upright_s_ = 0;
  fallen_ = slip_ = false;
  feat_ = {};
  rule_region_ = lda_region_ = PushRegion::kNone;
  classified_ = started_ = false;
  held_ = {};
  // The ramp fit's shape: an RC's response to a current step at the window's start, sampled at
  // the board's period, g_j = 1 − exp(−j·T/τ). For τ ≫ window it is the ramp j·T/τ; for a fast
  // board (τ ≪ window) it is a step, and the fit a difference of means.
  ramp_roll_mask_ = 0;
  for (int leg = 0; leg < 2; ++leg)
    for (int role : {model::kAnkleRoll, model::kHipRoll})
      if (cfg_.leg_channel[leg][role] >= 0) ramp_roll_mask_ |= 1u << cfg_.leg_channel[leg][role];
  for (int c = 0; c < cfg_.current.n_channels; ++c) {
    const double tau_s = cfg_.current.cal[c].filter_tau_s;
    ramp_w_sum_[c] = ramp_w2_[c] = 0;
    for (int j = 0; j < cfg_.ramp_window_samples; ++j) {
      const double tj = static_cast<double>(j + 1) * cfg_.ramp_sample_period_s;
      const double g = tau_s > 0 ? 1.0 - std::exp(-tj / tau_s) : 1.0;
      ramp_w_[c][j] = g;
      ramp_w_sum_[c] += g;
      ramp_w2_[c] += g * g;
    }
  }
  for (auto& r : ramp_ring_A_) r.fill(0.0);
  ramp_head_ = ramp_n_ = 0;
  ramp_pitch_Nm_ = ramp_roll_Nm_ = 0;
}

void PushEstimator::update_ramp_fit() {
  // Least squares of x_j − ref = A·g_j over the window, ref the reference samples' mean:
  // A = Σ g_j (x_j − ref) / Σ g_j², the current's change (A) had it stepped at the window's start.
  const int n = cfg_.current.n_channels;
  const int N = cfg_.ramp_window_samples, M = cfg_.ramp_reference_samples, L = N + M;
  for (int c = 0; c < n; ++c) ramp_ring_A_[c][ramp_head_] = reading_.raw_A[c];
  ramp_head_ = (ramp_head_ + 1) % L;
  if (ramp_n_ < L) ++ramp_n_;
  ramp_pitch_Nm_ = ramp_roll_Nm_ = 0;
  if (ramp_n_ < L) return;
  double pitch2 = 0, roll2 = 0;
  for (int c = 0; c < n; ++c) {
    if (c == cfg_.waist_channel || (reading_.saturated_mask & (1u << c)) != 0) continue;
    const std::array<double, kMaxRampSamples>& ring = ramp_ring_A_[c];
    // ramp_head_ is now the oldest sample: M reference samples, then the N of the window.
    double ref = 0;
    for (int k = 0; k < M; ++k) ref += ring[(ramp_head_ + k) % L];
    ref /= M;
    double proj = 0;
    for (int j = 0; j < N; ++j) proj += ramp_w_[c][j] * ring[(ramp_head_ + M + j) % L];
    const double di_A = (proj - ref * ramp_w_sum_[c]) / ramp_w2_[c];
    const double dtau_Nm = cfg_.current.cal[c].torque_constant_Nm_per_A * di_A;
    ((ramp_roll_mask_ & (1u << c)) != 0 ? roll2 : pitch2) += dtau_Nm * dtau_Nm;
  }
  ramp_pitch_Nm_ = std::sqrt(pitch2);
  ramp_roll_Nm_ = std::sqrt(roll2);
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
  const std::array<double, 3>& g = in.imu.gyro_radps;
  const std::array<double, 3>& a = in.imu.accel_mps2;
  // The gyro's bias and the standing specific force are learned with the current baseline.
  if (!base_i_.learned()) {
    for (int k = 0; k < 3; ++k) {
      gyro_sum_[k] += g[k];
      accel_sum_[k] += a[k];
    }
    ++imu_samples_;
    const double n = static_cast<double>(imu_samples_);
    for (int k = 0; k < 3; ++k) {
      gyro_bias_[k] = gyro_sum_[k] / n;
      accel_ref_[k] = accel_sum_[k] / n;
    }
    imu_ref_ = true;
  }
  const int yaw_axis = 3 - cfg_.pitch_axis - cfg_.roll_axis;
  pitch_rate_ = cfg_.pitch_sign * (g[cfg_.pitch_axis] - gyro_bias_[cfg_.pitch_axis]);
  roll_rate_ = cfg_.roll_sign * (g[cfg_.roll_axis] - gyro_bias_[cfg_.roll_axis]);
  yaw_rate_ = g[yaw_axis] - gyro_bias_[yaw_axis];
  // Tilt from a specific force (x forward, z up): pitching forward tips gravity towards −x.
  // tilt_roll_ is positive towards the robot's left, a turn about −x (the sense of coronal_dir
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
    tilt_of(accel_ref_, tilt_pitch_, tilt_roll_);
    tilt_primed_ = true;
  } else if (!tilt_primed_) {
    tilt_pitch_ = pitch_acc;
    tilt_roll_ = roll_acc;
    tilt_primed_ = true;
  } else {
    const double k = dt_s / (cfg_.tilt_tau_s + dt_s);
    tilt_pitch_ += pitch_rate_ * dt_s;
    tilt_roll_ -= roll_rate_ * dt_s;  // positive roll rate (about +x) tips the top to −y
    tilt_pitch_ += k * (pitch_acc - tilt_pitch_);
    tilt_roll_ += k * (roll_acc - tilt_roll_);
  }
  out.pitch_rate_radps = pitch_rate_;
  out.roll_rate_radps = roll_rate_;
  out.tilt_pitch_rad = tilt_pitch_;
  out.tilt_roll_rad = tilt_roll_;
  out.accel_fwd_mps2 = cfg_.pitch_sign * (a[fwd_axis] - accel_ref_[fwd_axis]);
  out.accel_left_mps2 = cfg_.roll_sign * (a[left_axis] - accel_ref_[left_axis]);
}

void PushEstimator::update_gravity(const SensorFrame& in, const JointCommand& last_cmd,
                                   Estimate& out) {
  const int nq = model_->nq();
  if (in.joints.flags == 0 && in.joints.n_joints == nq) {
    for (int j = 0; j < nq; ++j) q_rad_[j] = in.joints.q_rad[j];
  } else if (last_cmd.n_joints == nq) {
    for (int j = 0; j < nq; ++j) q_rad_[j] = last_cmd.q_rad[j];
  }  // else: keep the standing pose set at init
  // R_WP from the tilt (yaw does not matter for gravity). The IMU sits on the torso, above the
  // waist's yaw joint only, so its tilt is the pelvis's.
  // tilt_roll_ is about −x (positive left), the rotation about +x is its negative.
  const Eigen::Matrix3d R_WP = (Eigen::AngleAxisd(tilt_pitch_, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-tilt_roll_, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  model::gravity_torque(*model_, data_, std::span<const double>(q_rad_.data(), nq), R_WP,
                        model::Support::kDoubleByCom, std::span<double>(tau_g_Nm_.data(), nq));
  out.n_joints = static_cast<uint16_t>(nq);
  for (int j = 0; j < nq; ++j) out.tau_gravity_Nm[j] = tau_g_Nm_[j];
  out.load_share_left = data_.load_share[model::kLeft];
  const double share = data_.load_share[model::kLeft];
  if (share > cfg_.off_centre_share || 1.0 - share > cfg_.off_centre_share)
    out.flags |= kEstOffCentre;
  else
    out.flags &= ~kEstOffCentre;
}

void PushEstimator::update_currents(Estimate& out) {
  const int n = cfg_.current.n_channels;
  out.n_channels = static_cast<uint16_t>(n);
  out.saturated_mask = reading_.saturated_mask;
  if (reading_.saturated_mask != 0)
    out.flags |= kEstSaturated;
  else
    out.flags &= ~kEstSaturated;
  for (int c = 0; c < n; ++c) {
    const ChannelCalibration& cal = cfg_.current.cal[c];
    const int j = cfg_.channel_joint[c];
    const double tau = cal.torque_Nm(reading_.i_A[c]);
    r_Nm_[c] = tau - std::abs(tau_g_Nm_[j]);
    ext_Nm_[c] = base_r_.learned() ? std::abs(r_Nm_[c] - base_r_.mean(c)) : 0.0;
    out.current_A[c] = reading_.i_A[c];
    out.delta_current_A[c] = base_i_.learned() ? reading_.i_A[c] - base_i_.mean(c) : 0.0;
  }
  for (int j = 0; j < kMaxJoints; ++j) out.tau_ext_Nm[j] = 0.0;
  for (int c = 0; c < n; ++c) out.tau_ext_Nm[cfg_.channel_joint[c]] = ext_Nm_[c];
}

void PushEstimator::step(const SensorFrame& in, const JointCommand& last_cmd, int64_t t_ns,
                         Estimate& out) {
  out.t_ns = t_ns;
  out.push_onset = false;
  classified_ = false;
  const double dt_s = started_ ? static_cast<double>(t_ns - last_t_ns_) * 1e-9 : 0.0;
  started_ = true;
  last_t_ns_ = t_ns;
  check_inputs(in, t_ns, out);
  update_imu(in, dt_s, out);
  update_gravity(in, last_cmd, out);

  const bool current_ok = (out.flags & kCurrentFlags) == 0;
  if (current_ok)
    conv_.step(in.current, reading_);
  else
    reading_.fresh = false;
  if (reading_.fresh) update_currents(out);

  // Fall: tilted far or turning fast. Latched until upright and still for a while.
  const double tilt = std::hypot(tilt_pitch_, tilt_roll_);
  const double rate = std::hypot(pitch_rate_, roll_rate_);
  if ((out.flags & kImuFlags) == 0) {
    if (tilt > cfg_.fall_tilt_rad || rate > cfg_.fall_rate_radps) {
      fallen_ = true;
      upright_s_ = 0;
    } else if (fallen_ && tilt < 0.5 * cfg_.fall_tilt_rad && rate < 0.5 * cfg_.fall_rate_radps) {
      upright_s_ += dt_s;
      if (upright_s_ >= kFallUpright_s) fallen_ = false;
    }
  }
  if (fallen_)
    out.flags |= kEstFallen;
  else
    out.flags &= ~kEstFallen;

  if (reading_.fresh) detect(t_ns, dt_s, out);

  // Baselines: learned at start-up, then tracked while nothing happens.
  if (reading_.fresh) {
    const bool quiet = phase_ == Phase::kIdle && !fallen_ && total_Nm_ < cfg_.end_Nm &&
                       (out.flags & kImuFlags) == 0 && rate < kDirDeadband_radps;
    const uint32_t skip = reading_.saturated_mask;
    base_i_.update(reading_.i_A, t_ns, quiet, skip);
    base_raw_.update(reading_.raw_A, t_ns, quiet, skip);
    base_r_.update(r_Nm_, t_ns, quiet, skip);
  }
  if (base_r_.learned() && imu_ref_)
    out.flags &= ~kEstBaselineLearning;
  else
    out.flags |= kEstBaselineLearning;

  // Direction: from the push's window once classified, else the instantaneous rates.
  if (phase_ == Phase::kActive && !slip_) {
    out.sagittal_dir = held_.sagittal_dir;
    out.coronal_dir = held_.coronal_dir;
  } else {
    out.sagittal_dir = sign_of(pitch_rate_, kDirDeadband_radps);
    out.coronal_dir = static_cast<int8_t>(-sign_of(roll_rate_, kDirDeadband_radps));
  }
  out.region = held_.region;
  out.magnitude = held_.magnitude;
  out.push_Nm = held_.push_Nm;
  out.push_active = phase_ != Phase::kIdle && !slip_;
  out.push_onset_ns = onset_ns_;
  if (slip_)
    out.flags |= kEstFootSlip;
  else
    out.flags &= ~kEstFootSlip;
}

void PushEstimator::detect(int64_t t_ns, double dt_s, Estimate& out) {
  const int n = cfg_.current.n_channels;
  double sag = 0, cor = 0, total = 0, sag_counts = 0, cor_counts = 0;
  for (int c = 0; c < n; ++c) {
    const uint32_t bit = 1u << c;
    const double counts_over =
        base_raw_.learned()
            ? (reading_.raw_A[c] - base_raw_.mean(c)) * cfg_.current.cal[c].gain_V_per_V *
                  cfg_.current.cal[c].shunt_ohm / cfg_.current.cal[c].volts_per_count()
            : 0.0;
    if ((cfg_.sagittal_mask & bit) != 0) {
      sag += ext_Nm_[c];
      sag_counts += counts_over;
    }
    if ((cfg_.coronal_mask & bit) != 0) {
      cor += ext_Nm_[c];
      cor_counts += counts_over;
    }
    if (c != cfg_.waist_channel) total += ext_Nm_[c];
  }
  // The thesis's three numbers a cycle, per plane (SPEC §5).
  out.sagittal_counts_prev = out.sagittal_counts;
  out.coronal_counts_prev = out.coronal_counts;
  out.sagittal_counts = sag_counts;
  out.coronal_counts = cor_counts;
  out.sagittal_counts_dif = sag_counts - out.sagittal_counts_prev;
  out.coronal_counts_dif = cor_counts - out.coronal_counts_prev;
  const double a = have_sums_ && dt_s > 0 ? 1.0 - std::exp(-dt_s / cfg_.rate_smoothing_s) : 0.0;
  if (have_sums_ && dt_s > 0) {
    sag_rate_ += a * ((sag - sag_prev_Nm_) / dt_s - sag_rate_);
    cor_rate_ += a * ((cor - cor_prev_Nm_) / dt_s - cor_rate_);
    total_rate_ += a * ((total - total_prev_Nm_) / dt_s - total_rate_);
  }
  have_sums_ = true;
  sag_prev_Nm_ = sag;
  cor_prev_Nm_ = cor;
  total_prev_Nm_ = total;
  // The detection statistic is the sum over its quiet floor: the magnitude of zero-mean noise
  // is not zero-mean, and with the lag undone the floor is a visible fraction of the threshold.
  if (base_r_.learned()) {
    if (!floor_primed_) {
      floor_Nm_ = total;
      floor_primed_ = true;
      floor_n_ = 1;
    } else if (phase_ == Phase::kIdle && total - floor_Nm_ < cfg_.end_Nm && dt_s > 0) {
      // A running mean at first (one noisy first sample must not set the floor for seconds),
      // then the exponential average.
      ++floor_n_;
      const double w =
          std::max(1.0 / static_cast<double>(floor_n_), 1.0 - std::exp(-dt_s / kFloorTau_s));
      floor_Nm_ += w * (total - floor_Nm_);
    }
  }
  total = total - floor_Nm_;
  total_Nm_ = total;
  total_smooth_Nm_ +=
      (dt_s > 0 ? 1.0 - std::exp(-dt_s / kEndSmoothing_s) : 1.0) * (total - total_smooth_Nm_);
  out.sagittal_Nm = sag;
  out.coronal_Nm = cor;
  out.sagittal_rate_Nmps = sag_rate_;
  out.coronal_rate_Nmps = cor_rate_;

  update_ramp_fit();
  const bool can_detect =
      base_r_.learned() && floor_primed_ && !fallen_ && (out.flags & kImuFlags) == 0;
  const bool over = cfg_.onset_detector == OnsetDetector::kRampFit
                        ? ramp_pitch_Nm_ > cfg_.onset_Nm || ramp_roll_Nm_ > cfg_.onset_roll_Nm
                        : total > cfg_.onset_Nm && total_rate_ > cfg_.onset_rate_Nmps;
  switch (phase_) {
    case Phase::kIdle:
      if (can_detect && over)
        ++above_;
      else
        above_ = 0;
      if (above_ >= cfg_.onset_samples) {
        above_ = 0;
        phase_ = Phase::kWindow;
        onset_ns_ = t_ns;
        out.push_onset = true;
        feat_ = {};
        feat_.n_channels = n;
        window_gyro_peak_ = 0;
        active_s_ = quiet_s_ = 0;
        slip_ = false;
        held_.region = PushRegion::kNone;
        held_.magnitude = MagnitudeClass::kNone;
        held_.push_Nm = 0;
      }
      break;
    case Phase::kWindow:
    case Phase::kActive:
      active_s_ += dt_s;
      if (phase_ == Phase::kWindow) {
        double ank_sag = 0, ank_cor = 0;
        for (int leg = 0; leg < 2; ++leg) {
          const int ap = cfg_.leg_channel[leg][model::kAnklePitch];
          const int ar = cfg_.leg_channel[leg][model::kAnkleRoll];
          if (ap >= 0) ank_sag += ext_Nm_[ap];
          if (ar >= 0) ank_cor += ext_Nm_[ar];
        }
        double leg_sum = 0;
        for (int c = 0; c < n; ++c) {
          if (ext_Nm_[c] > feat_.peak_Nm[c]) {
            feat_.peak_Nm[c] = ext_Nm_[c];
            feat_.peak_signed_Nm[c] = r_Nm_[c] - base_r_.mean(c);
          }
          if (c != cfg_.waist_channel) leg_sum += feat_.peak_Nm[c];
        }
        feat_.leg_sum_Nm = leg_sum;
        // The peak of the combined ankle sum, kept as its two components at that moment.
        if (std::hypot(ank_sag, ank_cor) >
            std::hypot(feat_.ankle_sagittal_Nm, feat_.ankle_coronal_Nm)) {
          feat_.ankle_sagittal_Nm = ank_sag;
          feat_.ankle_coronal_Nm = ank_cor;
        }
        feat_.pitch_int_rad += pitch_rate_ * dt_s;
        feat_.roll_int_rad += roll_rate_ * dt_s;
        feat_.yaw_int_rad += yaw_rate_ * dt_s;
        // The time course, by segment of the window.
        const double since_s = static_cast<double>(t_ns - onset_ns_) * 1e-9;
        const int q = std::clamp(
            static_cast<int>(since_s / std::max(1e-6, cfg_.classify_s) * kFeatureSegments), 0,
            kFeatureSegments - 1);
        for (int c = 0; c < n; ++c) feat_.seg_sum_Nm[q][c] += r_Nm_[c] - base_r_.mean(c);
        ++feat_.seg_n[q];
        feat_.seg_gyro_rad[q][0] += pitch_rate_ * dt_s;
        feat_.seg_gyro_rad[q][1] += roll_rate_ * dt_s;
        feat_.seg_gyro_rad[q][2] += yaw_rate_ * dt_s;
        window_gyro_peak_ = std::max(window_gyro_peak_, std::hypot(pitch_rate_, roll_rate_));
        feat_.gyro_peak_radps = window_gyro_peak_;
        if (reading_.saturated_mask != 0) feat_.saturated = true;
        if (static_cast<double>(t_ns - onset_ns_) * 1e-9 >= cfg_.classify_s) {
          classify(out);
          phase_ = Phase::kActive;
        }
      } else {
        quiet_s_ = total_smooth_Nm_ < cfg_.end_Nm ? quiet_s_ + dt_s : 0.0;
        if (quiet_s_ >= cfg_.end_s || active_s_ > kMaxActive_s) {
          phase_ = Phase::kIdle;
          slip_ = false;
        }
      }
      if (fallen_) {
        phase_ = Phase::kIdle;
        slip_ = false;
      }
      break;
  }
}

void PushEstimator::classify(Estimate& out) {
  classified_ = true;
  rule_region_ = classify_by_rules(cfg_, feat_);
  lda_region_ = classify_by_lda(cfg_.trained, feat_);
  PushRegion r = cfg_.classifier == ClassifierKind::kRules ? rule_region_ : lda_region_;
  // A foot that slipped sideways: one leg's roll channels spike, the other leg and the sagittal
  // joints stay quiet, and the body does not turn (SPEC §7, thesis §13.5.8).
  double roll_leg[2] = {0, 0}, sag_all = 0;
  for (int leg = 0; leg < 2; ++leg) {
    for (int role : {model::kAnkleRoll, model::kHipRoll}) {
      const int c = cfg_.leg_channel[leg][role];
      if (c >= 0) roll_leg[leg] += feat_.peak_Nm[c];
    }
    for (int role : {model::kAnklePitch, model::kKnee, model::kHipPitch}) {
      const int c = cfg_.leg_channel[leg][role];
      if (c >= 0) sag_all += feat_.peak_Nm[c];
    }
  }
  const double big = std::max(roll_leg[0], roll_leg[1]), small = std::min(roll_leg[0], roll_leg[1]);
  slip_ = big > cfg_.slip_roll_Nm && big > 3.0 * small && sag_all < 0.5 * big &&
          window_gyro_peak_ < cfg_.slip_gyro_radps;
  if (slip_) r = PushRegion::kNone;
  held_.region = r;
  held_.sagittal_dir = sign_of(feat_.pitch_int_rad, 1e-4);
  held_.coronal_dir = static_cast<int8_t>(-sign_of(feat_.roll_int_rad, 1e-4));
  const int ri = static_cast<int>(r);
  if (ri >= 1 && ri <= 10) {
    // Per region, linear in the window's peaks and its early load (TrainedParams::magnitude).
    const std::array<double, kMagnitudeInputs>& m = cfg_.trained.magnitude[ri - 1];
    std::array<double, kMagnitudeInputs> u{};
    feat_.magnitude_inputs(cfg_.waist_channel, u);
    double est = 0;
    for (std::size_t k = 0; k < kMagnitudeInputs; ++k) est += m[k] * u[k];
    held_.push_Nm = std::max(0.0, est);
  } else {
    held_.push_Nm = ankle_sum_peak_Nm();
  }
  if (slip_) held_.push_Nm = 0.0;
  held_.magnitude = slip_                                 ? MagnitudeClass::kNone
                    : held_.push_Nm <= cfg_.soft_max_Nm   ? MagnitudeClass::kSoft
                    : held_.push_Nm <= cfg_.medium_max_Nm ? MagnitudeClass::kMedium
                                                          : MagnitudeClass::kHard;
  (void)out;
}

}  // namespace poise::est
