#pragma once
// Everything the push estimator and the IMU-only detector are built from, loaded once from
// config/estimators/<robot>_estimator.yaml (load_estimator_config). The current-sense chain's
// nominal values and the channel → joint map come from the robot YAML it names (one robot
// description); this file adds per-channel calibration overrides and the estimator's own
// thresholds. Not RT: loading allocates and throws ConfigError(file, field, reason).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/io/sensor_frame.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/current/current_converter.hpp"
#include "estimators/current/standing_baseline.hpp"
#include "estimators/push/estimate.hpp"
#include "estimators/push/push_features.hpp"

namespace poise::est {

// kRules: the thesis's trends. kLda, kLogistic: the trained linear classifier (the same scores in
// the loop), trained as a linear discriminant or by logistic regression.
enum class ClassifierKind : uint8_t { kRules, kLda, kLogistic };

// How a push's onset is found in the currents (docs/estimation.md, "Onset detection").
// kLeadLag: the sum of every leg channel's external torque with the RC lag undone by the
// lead-lag, over its quiet floor, above onset_Nm and rising. kRampFit: per channel, the RC's
// step response fitted to the last window_samples raw (lagged) samples against the mean of the
// reference_samples before them, which estimates the current's change without differentiating
// the counts; the changes' norm over the pitch channels and over the roll channels, each against
// its own threshold (the roll servos stand near zero torque, where they engage and disengage in
// quiet standing, so they get their own false-alarm margin).
enum class OnsetDetector : uint8_t { kLeadLag, kRampFit };
inline constexpr int kMaxRampSamples = 128;  // window + reference, samples

// kRampFit's directions (docs/estimation.md, "Onset directions"): besides the pitch and roll
// norms, the fitted changes of all leg channels projected on each of a few unit directions,
// |w · Δτ|, each against its own threshold. A direction is the principal one of a region's
// training pushes at their onset (what the push changes first, with its signs: both hips
// together for a chest push, the two knees against each other for a side shoulder push); one
// direction's noise is one channel's, where a norm over n channels adds n channels' noise, so a
// push along it crosses its threshold earlier. Learned by `poise-campaign --train` from a file
// that has none; their thresholds are the same margin over their quiet-standing peaks.
inline constexpr int kMaxOnsetDirections = 24;
struct OnsetDirection {
  int region = 0;                                // whose pushes it was learned from
  std::array<double, kMaxCurrentChannels> w{};  // unit; 0 on the waist
  double onset_Nm = 0;                           // 0: not tuned yet (measured, never fires)
};

// What a leg's sensed joint does (EstimatorConfig::leg_channel's second index): the model's one
// leg-joint ordering (model::LegJoint, hip yaw to ankle roll), so the estimator's channel roles,
// the model's Leg::q and the policy's leg slots cannot disagree.
using LegRole = model::LegJoint;
using model::kAnklePitch;
using model::kAnkleRoll;
using model::kHipPitch;
using model::kHipRoll;
using model::kKnee;
// The roll channels (coronal: judged against their own onset threshold, the foot-slip test) and
// the pitch channels (sagittal).
inline constexpr std::array<LegRole, 2> kRollRoles{kAnkleRoll, kHipRoll};
inline constexpr std::array<LegRole, 3> kPitchRoles{kAnklePitch, kKnee, kHipPitch};

// How `poise-campaign --train` fits the linear classifier (estimator YAML classifier.training).
struct TrainingParams {
  double lda_shrinkage = 0.05;  // pooled covariance shrunk this far towards its diagonal
  double logistic_l2 = 1e-3;    // L2 penalty on the standardised weights
  int logistic_iterations = 3000;
  double logistic_step = 0.5;  // gradient step on the mean log-loss
  // The magnitude regression's ridge penalty, on the inputs standardised over the region's
  // training pushes (the intercept is not penalised).
  double magnitude_ridge = 0.1;
};

// The thesis's rule trends (docs/method.md §7.3), as ratios of external-torque increments. Defaults
// are the values docs/estimation.md reports; the YAML may override each.
struct RuleParams {
  double coronal_ratio = 1.0;      // coronal sum / sagittal sum above this: a coronal push
  double one_leg_ratio = 2.5;      // one leg's sagittal sum / the other's above this: a leg push
  double thigh_hip_ratio = 0.5;    // pushed leg's hip / ankle above this: thigh (R4/R6), else shin
  double pelvis_hip_ratio = 0.25;  // both legs, hips / ankles below this: pelvis (R8)
  double side_ratio = 1.3;         // both legs, one side's upper-body sum / other's: R2/R3, else R1
  double yaw_side_ratio = 0.15;    // |yaw| / |pitch| of the gyro above this: a shoulder (the twist)
  double knee_roll_ratio = 0.6;    // coronal: leg rolls / ankle rolls above this: knee (R10)
};

// What `poise-campaign --train` learns from simulated pushes (docs/estimation.md): a linear
// classifier, score_k = w_k · x + b_k over the feature vector (push_features.hpp), largest wins,
// trained either as a linear discriminant or by multinomial logistic regression (method); and the
// per-region regression from the window's features to the push's torque about the feet.
inline constexpr auto kMagnitudeInputs = static_cast<std::size_t>(5 + 2 * kFeatureSegments);
struct TrainedParams {
  // [region − 1]: push_Nm = m · u, u = PushFeatures::magnitude_inputs: the leg channels' peak
  // sum, the ankle sums' peak, the gyro's peak, the joints' load in each of the window's
  // segments, the commanded motion in the window (PushFeatures::cmd_move_rad), the body's turn
  // in each segment, and 1. Fitted by ridge least squares on the relative error of the training
  // pushes (TrainingParams::magnitude_ridge). The time course carries the size of a hard push
  // before the feet tip and the ankles plateau, and under a controller that answers the push
  // the part of it before the answer; the commanded motion takes out what the answer adds to
  // the currents. Untrained: the ankle sum alone.
  using MagnitudeRows = std::array<std::array<double, kMagnitudeInputs>, 10>;
  static constexpr MagnitudeRows ankle_sum_only() {
    MagnitudeRows m{};
    for (auto& row : m) row[1] = 1.0;
    return m;
  }
  MagnitudeRows magnitude = ankle_sum_only();
  // Per controller, its own regression, trained on its own trials (the same push draws other
  // currents under a controller that answers it); a controller not listed uses `magnitude`.
  struct ControllerMagnitude {
    std::string controller;
    MagnitudeRows magnitude{};
  };
  std::vector<ControllerMagnitude> magnitude_by_controller;
  // The rows for a controller (not RT: init picks them once).
  const MagnitudeRows& magnitude_for(const std::string& controller) const {
    for (const ControllerMagnitude& c : magnitude_by_controller)
      if (c.controller == controller) return c.magnitude;
    return magnitude;
  }
  // Detection thresholds tuned to one false-alarm margin over quiet standing (both detectors
  // alike); 0 = not tuned, the estimator YAML's values stand.
  double onset_Nm = 0, imu_gyro_radps = 0, imu_accel_mps2 = 0;
  double onset_roll_Nm = 0;    // kRampFit's roll-channel threshold
  std::vector<OnsetDirection> onset_directions;  // kRampFit's directions, with their thresholds
  std::string method = "lda";  // how w and b were trained: "lda" or "logistic"
  int n_features = 0;
  std::vector<int> classes;                         // region numbers, 1..10
  std::vector<std::vector<double>> w;               // [class][feature]
  std::vector<double> b;                            // [class]
  std::vector<double> feature_mean, feature_scale;  // x = (f - mean) / scale
};

// The robot's own motion (docs/estimation.md, "Own motion"): what the servos draw to move the
// limbs along the command, predicted and subtracted before anything is judged. Hobby servos report
// no angle, so the joint angles are the command as the servos track it: a position loop with a
// derivative term is, for the output, a first-order lag of (derivative_s + full-duty error /
// no-load speed), ≈ 30 ms for the RS-1270, and the limbs' inertia a second, shorter one. The
// current then carries the torque that accelerates the links (InertialTorque, from the robot
// model) on top of gravity's, and the motor's no-load current whenever it turns.
struct OwnMotionConfig {
  bool enabled = false;
  double tracking_lag_s = 0.03;          // the servo loop's lag of the output behind the command
  double mechanical_lag_s = 0.005;       // the limbs' (a second lag after the first)
  double noload_A = 0.145;               // a turning motor draws this much more ...
  double noload_full_speed_radps = 0.5;  // ... from this speed up (ramping from zero)
  // The most a servo can deliver (the RS-1270's stall torque, 3.43 N·m at 7.4 V): the predicted
  // effort is capped here. The link inertia of a commanded step asks for tens of N·m that no
  // servo gives; the real joint follows more slowly. Unit: [N·m]
  double max_torque_Nm = 3.43;
};

// Re-learning the standing baseline once the robot stands somewhere new (docs/estimation.md,
// "A new stance"): a step, or a pose answer and its return, re-seats the feet and the servos'
// gear play, and the standing currents learned at start-up no longer hold. Only after the
// controller has moved the legs at least after_move_rad from the pose the baseline was learned in
// and brought every one back within at_pose_rad of it; then, once the robot has stood still for
// still_s (pitch and roll rate below still_radps, no classification window open, the onset
// statistic below its thresholds), the baseline is the mean over the next learn_s, provided the
// two halves of that window agree within steady_Nm on every channel (the currents steady: no slow
// push growing) and no channel's baseline moves by more than max_shift_Nm (refused otherwise).
// A lean or a slow push on a robot whose legs have not moved never opens the gate.
struct BaselineRelearnConfig {
  bool enabled = false;
  double after_move_rad = 0.1;  // Unit: [rad]
  double at_pose_rad = 0.02;    // Unit: [rad]
  double still_s = 0.3;         // Unit: [s]
  double still_radps = 0.05;    // Unit: [rad/s]
  double learn_s = 0.2;         // Unit: [s]
  double steady_Nm = 0.02;      // Unit: [N·m]
  double max_shift_Nm = 0.5;    // Unit: [N·m]
};

struct EstimatorConfig {
  std::string file;        // this file, for messages
  std::string robot_yaml;  // resolved path

  // Current sensing.
  CurrentConverterConfig current{};
  std::array<int, kMaxCurrentChannels> channel_joint{};  // joint index (robot order) per channel
  std::array<std::string, kMaxCurrentChannels> channel_short{};  // LAL, LAR, ... per channel
  double max_current_age_s = 0.05;
  double max_imu_age_s = 0.05;
  StandingBaselineConfig baseline{};
  BaselineRelearnConfig relearn{};  // baseline.relearn

  // Planes (docs/method.md §5.2): which channels enter each plane's sum. Knees out of the sagittal
  // sum by default, as the thesis did (§13.2).
  uint32_t sagittal_mask = 0, coronal_mask = 0;
  // The channel of each leg joint, -1 when it is not sensed: [leg][model::LegJoint] (the
  // model's one leg-joint ordering; TigerBot senses every leg joint but the hip yaw); and the
  // waist's.
  std::array<std::array<int, model::kLegJoints>, 2> leg_channel{};
  int waist_channel = -1;

  // IMU: the board's mounting (the robot model's R_IS, row-major: v_imu_link = R_IS · v_sensor),
  // applied to every gyro and accelerometer sample first (imu_in_link_frame); then base-frame
  // pitch and roll rates from the link's axes (rate = sign · gyro[axis]).
  std::array<double, 9> R_IS{1, 0, 0, 0, 1, 0, 0, 0, 1};
  int pitch_axis = 1, roll_axis = 0;
  double pitch_sign = 1.0, roll_sign = 1.0;
  double tilt_tau_s = 1.0;  // complementary filter: gyro short-term, accel long-term

  // Push detection on the summed external torque (both planes, all leg channels).
  double onset_Nm = 0.12;        // sum over the baseline above this ...
  double onset_rate_Nmps = 2.0;  // ... and rising at least this fast ...
  int onset_samples = 3;         // ... for this many fresh samples in a row
  double end_Nm = 0.06;          // the push is over when the sum stays below this ...
  double end_s = 0.15;           // ... for this long
  double classify_s = 0.12;      // region and class decided this long after onset
  double rate_smoothing_s = 0.01;
  // kRampFit (OnsetDetector): onset_Nm is then the pitch channels' threshold, onset_roll_Nm the
  // roll channels' (hip and ankle roll); rate and floor are not used.
  OnsetDetector onset_detector = OnsetDetector::kLeadLag;
  int ramp_window_samples = 10;         // the fitted step response's length
  int ramp_reference_samples = 20;      // the level before it
  double ramp_sample_period_s = 0.001;  // the board's sample period (the fitted shape's time axis)
  double onset_roll_Nm = 0.12;
  // The trained file's onset directions (TrainedParams::onset_directions), for the loop.
  int n_onset_directions = 0;
  std::array<OnsetDirection, kMaxOnsetDirections> onset_direction{};

  OwnMotionConfig own_motion{};

  // Magnitude: push_Nm from the window's peaks by the region's trained regression
  // (TrainedParams::magnitude); class by thresholds on push_Nm.
  double soft_max_Nm = 2.75, medium_max_Nm = 5.5;

  // Not a push (docs/method.md §7.4, thesis §13.5.8).
  double fall_tilt_rad = 0.5;      // tilt beyond this: fallen
  double fall_rate_radps = 2.5;    // or rotating faster than this
  double slip_roll_Nm = 0.4;       // one leg's roll channels jump by this ...
  double slip_gyro_radps = 0.15;   // ... while the body hardly turns
  double off_centre_share = 0.65;  // load share of one foot above this: off-centre stance
  // The body's rebound after a push: until the body has settled (pitch and roll rate below
  // settled_radps and the onset statistic below its threshold, for settled_s; or rebound_max_s
  // after the last kept push's onset), an event estimated no larger than rebound_fraction × that
  // push is its rebound, not a new push.
  double rebound_fraction = 1.0;
  double settled_radps = 0.05;  // Unit: [rad/s]
  double settled_s = 0.3;       // Unit: [s]
  double rebound_max_s = 3.0;   // Unit: [s]

  // The IMU-only baseline detector: |pitch or roll rate| (bias removed) above gyro_radps, or the
  // horizontal specific force's change from standing above accel_mps2, for samples in a row.
  double imu_gyro_radps = 0.1;
  double imu_accel_mps2 = 0.6;
  int imu_samples = 3;
  // Its estimate of the push's torque about the feet (ImuOnlyDetector): the body's angular
  // acceleration, the gyro rate differenced and low-passed over this. Unit: [s]
  double imu_alpha_smoothing_s = 0.02;
  // Its torque, as sagittal_Nm / coronal_Nm, in the current estimator's plane-sum scale: the
  // median ratio of the plane sums' peak to the rigid-body torque's over the same push window
  // (tuning seed, hold and poise, R1, R9, R10). A controller's thresholds on the plane sums
  // (poise's onset_Nm, full_Nm) then mean the same push for either estimate.
  double imu_plane_sum_scale = 0.42;
  // ... and where it landed, as far as the IMU tells (high or low on the body), judged over
  // this long from its onset. Unit: [s]
  double imu_height_window_s = 0.01;

  ClassifierKind classifier = ClassifierKind::kRules;
  RuleParams rules{};
  TrainingParams training{};
  TrainedParams trained{};
  std::string trained_file;  // resolved path, "" when not given
  // The controller that runs beside the estimator (poised's `controller:`, a campaign trial's):
  // the magnitude regression is its own when the trained file has one
  // (TrainedParams::magnitude_for). Not read from the estimator YAML: the caller sets it.
  std::string controller;
};

// Reads path and the robot YAML it names. Throws ConfigError(file, field, reason). A trained
// classifier kind needs its trained_file, trained by the same method, unless require_trained is
// false (poise-campaign --train, which writes it): then a missing or other file is ignored.
// trained_file, when given, replaces the YAML's classifier.trained_file (poise-campaign --trained).
EstimatorConfig load_estimator_config(const std::string& path, bool require_trained = true,
                                      const std::string& trained_file = "");

// Reads an LDA parameter file (what --train writes). Throws ConfigError.
TrainedParams load_trained_params(const std::string& path);
// Writes one. Throws ConfigError(path, "", reason) when the file cannot be written.
void save_trained_params(const std::string& path, const TrainedParams& p,
                         const std::string& comment);

// RT-safe. The magnitude class of an estimated push torque about the feet: soft up to
// soft_max_Nm, medium up to medium_max_Nm, hard beyond (docs/method.md §5.4). Both estimators
// class their push_Nm by it.
inline MagnitudeClass magnitude_class(const EstimatorConfig& cfg, double push_Nm) {
  return push_Nm <= cfg.soft_max_Nm     ? MagnitudeClass::kSoft
         : push_Nm <= cfg.medium_max_Nm ? MagnitudeClass::kMedium
                                        : MagnitudeClass::kHard;
}

// RT-safe. A sample's gyro and accelerometer rotated from the board's axes into the imu link's
// frame by cfg.R_IS (the calibrated mounting; identity without a calibration).
inline ImuReading imu_in_link_frame(const EstimatorConfig& cfg, const ImuReading& in) {
  ImuReading out = in;
  const std::array<double, 9>& R = cfg.R_IS;
  for (int r = 0; r < 3; ++r) {
    out.gyro_radps[r] = R[3 * r] * in.gyro_radps[0] + R[3 * r + 1] * in.gyro_radps[1] +
                        R[3 * r + 2] * in.gyro_radps[2];
    out.accel_mps2[r] = R[3 * r] * in.accel_mps2[0] + R[3 * r + 1] * in.accel_mps2[1] +
                        R[3 * r + 2] * in.accel_mps2[2];
  }
  return out;
}

}  // namespace poise::est
