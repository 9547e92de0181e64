#pragma once
// The baseline the current-based estimator is measured against: the push estimate from the
// neck IMU alone, a complete Estimate that a controller can be driven by in place of the
// current-based one (docs/estimation.md, "The IMU-only estimate").
//
// Detection: a push is declared when the pitch or roll rate (gyro bias removed) exceeds
// imu_gyro_radps, or the horizontal specific force moves more than imu_accel_mps2 from its
// standing value, for imu_samples fresh samples in a row. Bias and standing reference are
// learned over the same start-up window as the current baseline.
//
// Torque: per plane, the external torque about the feet that turns the body as the gyro sees
// it turn, with the body taken as one rigid inverted pendulum on the soles (ImuTorqueModel):
//     tau = I_feet · alpha − M g h · (tilt − standing tilt)
// alpha the gyro rate differenced and low-passed (imu_alpha_smoothing_s). Its magnitude is
// sagittal_Nm / coronal_Nm over the push's window only (the detector's onset to classify_s
// after it; 0 otherwise: before it the differenced gyro's quiet noise reaches a controller's
// onset, after it the body turns by the controller's own answer), the same fields the
// current-based estimator fills with its plane sums. push_Nm is the window's peak of their
// norm, and the class comes from it by the one mapping (magnitude_class). Direction from the
// rates at the onset. Where the push landed only as far as one turning body tells: high or low
// on it (imu_height_window_s from the onset), R1 / none sagittal, R9 / R10 coronal; which leg,
// or a shoulder from the chest, it cannot say. Fall: the same test as the current estimator's
// (FallTest).
// It reads no currents: the current flags are never set.
//
// Copy and move: plain value type.

#include <array>
#include <cstdint>

#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimator_config.hpp"
#include "estimators/push/estimator_stage.hpp"
#include "estimators/push/fall_test.hpp"

namespace poise::est {

// The whole body as a rigid inverted pendulum on the midpoint of the two soles, in the
// standing pose: its moment of inertia about the pitch (y) and roll (x) axes through that point,
// and its gravity stiffness M g h (h the centre of mass's height over the soles).
struct ImuTorqueModel {
  double I_pitch_kgm2 = 0, I_roll_kgm2 = 0;  // Unit: [kg·m^2]
  double mgh_Nm = 0;                         // Unit: [N·m/rad]
};
// Not RT (allocates the model's working memory).
ImuTorqueModel imu_torque_model(const model::RobotModel& model);

class ImuOnlyDetector final : public EstimatorStage {
 public:
  // Not RT-safe only by convention; allocates nothing.
  void init(const EstimatorConfig& cfg, const ImuTorqueModel& body);
  // RT-safe. Writes every field of out each cycle, whatever out held (poised hands it a
  // zeroed record every cycle): the last cycle's estimate, updated.
  void step(const SensorFrame& in, const JointCommand& last_cmd, int64_t t_ns,
            Estimate& out) override;

  // The largest detection statistic seen since init, in units of its threshold (max of
  // gyro/threshold and accel/threshold), outside pushes: how close quiet standing came to a
  // false alarm. Used to tune the thresholds to a false-alarm rate.
  double quiet_peak_ratio() const { return quiet_peak_; }
  // The statistic of the last fresh sample, in units of its threshold.
  double ratio() const { return ratio_; }
  // True in the one cycle where the push in progress got its push_Nm and class.
  bool classified() const { return classified_; }
  // The signed torque estimate of the last fresh sample: + forwards / towards the left.
  double sagittal_signed_Nm() const { return tau_[0]; }
  double coronal_signed_Nm() const { return tau_[1]; }

 private:
  void update(const SensorFrame& in, int64_t t_ns, Estimate& out);
  Estimate last_{};  // the estimate of the last cycle, which this one updates
  EstimatorConfig cfg_{};
  ImuTorqueModel body_{};
  bool started_ = false, learned_ = false, active_ = false, in_window_ = false;
  bool classified_ = false;
  int64_t t_start_ns_ = 0, last_rx_ns_ = -1, onset_ns_ = 0, last_t_ns_ = 0, last_fresh_ns_ = 0;
  std::array<double, 3> gyro_sum_{}, accel_sum_{}, gyro_bias_{}, accel_ref_{};
  int64_t n_ = 0;
  int above_ = 0;
  double below_s_ = 0, ratio_ = 0, quiet_peak_ = 0;
  double tilt_pitch_ = 0, tilt_roll_ = 0, ref_pitch_ = 0, ref_roll_ = 0;
  bool tilt_primed_ = false, rates_primed_ = false;
  // Per plane (0 sagittal, 1 coronal), in the senses of the tilt (forwards, left): the last
  // rate, the low-passed angular acceleration, the torque, its magnitude's smoothed rate.
  std::array<double, 2> rate_prev_{}, alpha_{}, tau_{}, mag_prev_{}, mag_rate_{};
  std::array<double, 2> peak_Nm_{};  // the window's peak magnitude per plane
  // The height test over imu_height_window_s from the onset: per plane, the integral of the
  // specific force's change times the rate, in the tilt's senses. Unit: [m/s·rad/s]
  std::array<double, 2> height_{};
  PushRegion region_ = PushRegion::kNone;
  double push_Nm_ = 0;
  MagnitudeClass magnitude_ = MagnitudeClass::kNone;
  FallTest fall_{};
};

}  // namespace poise::est
