#pragma once
// The current-based push estimator (docs/method.md §2–§7): counts → amps → torque per channel,
// external torque per joint over the model's gravity torque, the thesis's plane sums, direction
// from the gyro, onset detection, location and magnitude, fall and foot-slip recognition.
//
// Per fresh current sample, for channel c on joint j:
//   tau_c   = K_c · (I_c − I_idle,c)                      what the servo's current carries
//   r_c     = tau_c − |tau_g,j(q, R_WP)|                  beyond the model's gravity torque
//   ext_c   = | r_c − r̄_c |                               r̄_c: r_c's standing baseline
// ext_c is a lower bound on the external torque's magnitude at j (the current has no sign).
// Gravity uses the commanded pose (hobby servos report no angle; measured angles when the driver
// has them) and the IMU's tilt, with the weight split between the feet by where the centre of
// mass lies (the model's lever rule), so an off-centre stance or a balancing pose changes the
// expected currents instead of looking like a push. r̄_c takes up what the model cannot know
// (gear friction, the two legs squeezing each other in double support).
//
// A push begins when the sum of ext over the leg channels is above onset_Nm and rising for
// onset_samples fresh samples; classify_s later its region (both classifiers run; the config
// picks the one reported), magnitude and direction are decided from the window's peaks. A foot
// slip (one leg's roll channels spike while the body does not turn) retracts the push.
//
// Copy and move: not copyable (owns the model's working memory); init once, step per cycle.

#include <array>
#include <cstdint>
#include <memory>

#include "estimators/current/current_converter.hpp"
#include "estimators/current/standing_baseline.hpp"
#include "estimators/model/robot_data.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimator_config.hpp"
#include "estimators/push/estimator_stage.hpp"
#include "estimators/push/push_features.hpp"

namespace poise::est {

class PushEstimator final : public EstimatorStage {
 public:
  PushEstimator() = default;
  PushEstimator(const PushEstimator&) = delete;
  PushEstimator& operator=(const PushEstimator&) = delete;

  // Not RT-safe: loads the robot model named by cfg.robot_yaml and sizes everything. Throws
  // ConfigError. May be called again to restart from scratch (baseline relearned).
  void init(const EstimatorConfig& cfg);
  // As above with an already loaded model (shared, read-only; must outlive this estimator).
  void init(const EstimatorConfig& cfg, std::shared_ptr<const model::RobotModel> model);

  // RT-safe: no allocation, no locks, no system calls.
  void step(const SensorFrame& in, const JointCommand& last_cmd, int64_t t_ns,
            Estimate& out) override;

  // What the last classification saw and what both classifiers said (for campaigns, which
  // compare the classifiers on the same push). classified() is true in the one cycle where the
  // decision was made.
  bool classified() const { return classified_; }
  const PushFeatures& features() const { return feat_; }
  PushRegion rule_region() const { return rule_region_; }
  PushRegion lda_region() const { return lda_region_; }
  // The largest pitch/roll rate within the classification window. Unit: [rad/s]
  double window_gyro_peak_radps() const { return window_gyro_peak_; }
  double ankle_sum_peak_Nm() const {
    return std::hypot(feat_.ankle_sagittal_Nm, feat_.ankle_coronal_Nm);
  }
  // The detection statistic: kLeadLag, the leg channels' external torque over its quiet floor;
  // kRampFit, the pitch channels' fitted torque change (detection_roll_Nm: the roll channels').
  // Unit: [N·m]
  double detection_Nm() const {
    return cfg_.onset_detector == OnsetDetector::kRampFit ? ramp_pitch_Nm_ : total_Nm_;
  }
  double detection_roll_Nm() const { return ramp_roll_Nm_; }
  const EstimatorConfig& config() const { return cfg_; }
  const model::RobotModel& robot_model() const { return *model_; }

 private:
  enum class Phase : uint8_t { kIdle, kWindow, kActive };

  void check_inputs(const SensorFrame& in, int64_t t_ns, Estimate& out);
  void update_imu(const SensorFrame& in, double dt_s, Estimate& out);
  void update_gravity(const SensorFrame& in, const JointCommand& last_cmd, Estimate& out);
  void update_currents(Estimate& out);
  void detect(int64_t t_ns, double dt_s, Estimate& out);
  void update_ramp_fit();
  void classify(Estimate& out);

  EstimatorConfig cfg_{};
  std::shared_ptr<const model::RobotModel> model_;
  model::RobotData data_;
  CurrentConverter conv_;
  CurrentReading reading_{};
  StandingBaseline base_i_, base_raw_, base_r_;
  std::array<double, kMaxJoints> q_rad_{}, tau_g_Nm_{};
  std::array<double, kMaxCurrentChannels> r_Nm_{}, ext_Nm_{};

  // IMU state.
  std::array<double, 3> gyro_sum_{}, accel_sum_{}, gyro_bias_{}, accel_ref_{};
  int64_t imu_samples_ = 0;
  bool imu_ref_ = false, tilt_primed_ = false;
  double pitch_rate_ = 0, roll_rate_ = 0, yaw_rate_ = 0;
  double tilt_pitch_ = 0, tilt_roll_ = 0;

  // kRampFit: the last window + reference raw samples per channel (a ring), the step
  // response's weights per channel (they depend on its RC constant) and their squares' sum.
  std::array<std::array<double, kMaxRampSamples>, kMaxCurrentChannels> ramp_ring_A_{};
  std::array<std::array<double, kMaxRampSamples>, kMaxCurrentChannels> ramp_w_{};
  std::array<double, kMaxCurrentChannels> ramp_w_sum_{}, ramp_w2_{};
  uint32_t ramp_roll_mask_ = 0;
  int ramp_head_ = 0, ramp_n_ = 0;
  double ramp_pitch_Nm_ = 0, ramp_roll_Nm_ = 0;

  // Sums and detection.
  bool have_sums_ = false, floor_primed_ = false;
  double floor_Nm_ = 0, total_smooth_Nm_ = 0;
  int64_t floor_n_ = 0;
  double total_Nm_ = 0, total_rate_ = 0;
  double sag_prev_Nm_ = 0, cor_prev_Nm_ = 0, total_prev_Nm_ = 0;
  double sag_rate_ = 0, cor_rate_ = 0;
  Phase phase_ = Phase::kIdle;
  int above_ = 0;
  int64_t onset_ns_ = 0, last_t_ns_ = 0;
  double quiet_s_ = 0, active_s_ = 0;
  double window_gyro_peak_ = 0;
  bool fallen_ = false, slip_ = false;
  double upright_s_ = 0;
  PushFeatures feat_{};
  PushRegion rule_region_ = PushRegion::kNone, lda_region_ = PushRegion::kNone;
  bool classified_ = false;
  bool started_ = false;
  Estimate held_{};  // the outputs that persist between cycles (region, class, direction)
};

}  // namespace poise::est
