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
#include "estimators/model/inertial_torque.hpp"
#include "estimators/model/robot_data.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimator_config.hpp"
#include "estimators/push/estimator_stage.hpp"
#include "estimators/push/fall_test.hpp"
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
  bool classified() const { return st_.push.classified; }
  const PushFeatures& features() const { return st_.push.feat; }
  PushRegion rule_region() const { return st_.push.rule_region; }
  PushRegion lda_region() const { return st_.push.lda_region; }
  // The largest pitch/roll rate within the classification window. Unit: [rad/s]
  double window_gyro_peak_radps() const { return st_.push.feat.gyro_peak_radps; }
  double ankle_sum_peak_Nm() const {
    return std::hypot(st_.push.feat.ankle_sagittal_Nm, st_.push.feat.ankle_coronal_Nm);
  }
  // The detection statistic: kLeadLag, the leg channels' external torque over its quiet floor;
  // kRampFit, the pitch channels' fitted torque change (detection_roll_Nm: the roll channels').
  // Unit: [N·m]
  double detection_Nm() const {
    return cfg_.onset_detector == OnsetDetector::kRampFit ? st_.ramp.pitch_Nm : st_.sums.total_Nm;
  }
  double detection_roll_Nm() const { return st_.ramp.roll_Nm; }
  // kRampFit: each channel's fitted torque change, signed, and its projection on onset
  // direction k (EstimatorConfig::onset_direction). Unit: [N·m]
  const std::array<double, kMaxCurrentChannels>& ramp_change_Nm() const { return st_.ramp.change_Nm; }
  double onset_direction_Nm(int k) const { return st_.ramp.direction_Nm[static_cast<std::size_t>(k)]; }
  // own_motion: per channel the predicted servo effort before any low-pass (what the servo's
  // current should carry for gravity and the commanded motion), and the predicted joint angle.
  // Unit: [N·m], [rad]
  double own_motion_effort_Nm(int channel) const { return st_.motion.effort_Nm[channel]; }
  double predicted_q_rad(int joint) const { return st_.motion.q_rad[joint]; }
  // How often the standing baseline was learned again in a new stance (baseline.relearn), and
  // how often a finished window was refused (the currents not steady, or a channel beyond
  // max_shift_Nm).
  int baseline_relearned() const { return st_.relearn.done; }
  int baseline_relearn_refused() const { return st_.relearn.refused; }
  // The largest move of any channel's baseline at the last relearning. Unit: [N·m]
  double baseline_relearn_shift_Nm() const { return st_.relearn.shift_Nm; }
  const EstimatorConfig& config() const { return cfg_; }
  const model::RobotModel& robot_model() const { return *model_; }

 private:
  enum class Phase : uint8_t { kIdle, kWindow, kActive };

  // The ramp fit's weights: per channel, the RC's step response sampled at the board's period,
  // and which channels are roll channels. Constant after init (they follow from the config).
  struct RampShape {
    std::array<std::array<double, kMaxRampSamples>, kMaxCurrentChannels> w{};
    std::array<double, kMaxCurrentChannels> w_sum{}, w2{};
    uint32_t roll_mask = 0;
  };

  // Everything that changes cycle by cycle, in one place: init() resets it as a whole.
  struct ImuState {  // update_imu
    std::array<double, 3> gyro_sum{}, accel_sum{};  // sums over the learning window
    std::array<double, 3> gyro_bias{}, accel_ref{};  // the standing gyro bias and specific force
    int64_t samples = 0;
    bool ref_learned = false, tilt_primed = false;
    double pitch_rate = 0, roll_rate = 0, yaw_rate = 0;  // base frame, bias removed. [rad/s]
    double tilt_pitch = 0, tilt_roll = 0;                // complementary filter. [rad]
    double ref_pitch = 0, ref_roll = 0;  // the standing tilt (of accel_ref). [rad]
  };
  struct TorqueState {  // update_gravity, update_currents
    std::array<double, kMaxJoints> q_rad{};     // the pose gravity is computed for
    std::array<double, kMaxJoints> tau_g_Nm{};  // the model's gravity torque, signed
    // Per channel: what the current carries beyond the model (r), and |r − r̄| (ext). [N·m]
    std::array<double, kMaxCurrentChannels> r_Nm{}, ext_Nm{};
  };
  struct RampState {  // update_ramp_fit: the last window + reference raw samples per channel
    std::array<std::array<double, kMaxRampSamples>, kMaxCurrentChannels> ring_A{};
    int head = 0, n = 0;
    double pitch_Nm = 0, roll_Nm = 0;  // the fitted torque change's norm per channel group
    std::array<double, kMaxCurrentChannels> change_Nm{};  // per channel, signed (0: not fitted)
    std::array<double, kMaxOnsetDirections> direction_Nm{};  // |w_k · change| per direction
    bool direction_over = false;  // some tuned direction above its threshold
  };
  struct MotionState {  // update_own_motion: the command as the servos track it
    bool primed = false, filters_primed = false;
    std::array<double, kMaxJoints> lag_rad{};   // the first lag's output
    std::array<double, kMaxJoints> q_rad{};     // the second's: the joints' predicted angles
    std::array<double, kMaxJoints> dq_radps{};  // their speed
    std::array<double, kMaxJoints> tau_Nm{};    // the inertial torque (moving the links), signed
    // Gravity on the predicted pose at the standing tilt: what the command alone changes (the
    // onset's prediction; a push's own tilt must stay in what the detector sees). [N·m]
    std::array<double, kMaxJoints> tau_ref_Nm{};
    // Per channel, the predicted servo effort |tau| + K·I_noload, low-passed as the measured
    // currents are: as i_A (lag undone; gravity at the tilt, as without own_motion) and as raw_A
    // (the board's RC; gravity at the standing tilt, for the onset). [N·m]
    std::array<double, kMaxCurrentChannels> fast_Nm{}, rc_Nm{};
    std::array<double, kMaxCurrentChannels> effort_Nm{};  // before the low-pass
  };
  struct SumState {  // update_sums: the plane sums and the lead-lag detector's statistic
    bool have_prev = false, floor_primed = false;
    double sag_prev_Nm = 0, cor_prev_Nm = 0, total_prev_Nm = 0;
    double sag_rate = 0, cor_rate = 0, total_rate = 0;  // smoothed. [N·m/s]
    double floor_Nm = 0;  // the statistic's quiet floor
    int64_t floor_n = 0;
    double total_Nm = 0, total_smooth_Nm = 0;  // over the floor; smoothed for the end test
  };
  struct PushState {  // the push in progress: detect's steps and classify
    Phase phase = Phase::kIdle;
    int above = 0;  // fresh samples in a row over the onset threshold
    int64_t onset_ns = 0;
    double active_s = 0, quiet_s = 0;
    bool slip = false;       // classified as a foot slip: retracted
    bool withdrawn = false;  // classified as no push (magnitude not above onset_Nm): retracted
    PushFeatures feat{};
    PushRegion rule_region = PushRegion::kNone, lda_region = PushRegion::kNone;
    bool classified = false;  // in this cycle
    std::array<double, kMaxJoints> cmd_onset_rad{};  // the command at the onset
    // The last kept push, and whether the body has been still since (its rebound is over).
    bool settled = true;
    double still_s = 0, last_kept_Nm = 0;
    int64_t last_kept_onset_ns = 0;
    Estimate held{};          // what persists between cycles: region, class, N·m, direction
  };
  struct RelearnState {  // update_relearn: the standing baseline learned again in a new stance
    bool pose_set = false;
    std::array<double, kMaxJoints> pose_rad{};  // the command the baseline was learned in
    bool moved = false;                         // the legs left that pose since
    int64_t last_t_ns = 0;
    double still_s = 0, window_s = 0;  // stood still this long; into the averaging window
    // The window's sums: r per half (the steadiness test), the currents over all of it.
    std::array<std::array<double, kMaxCurrentChannels>, 2> r_sum{};
    std::array<int, 2> n{};
    std::array<double, kMaxCurrentChannels> i_sum{}, raw_sum{};
    int done = 0, refused = 0;
    double shift_Nm = 0;  // the last relearning's largest move of a channel's baseline
  };
  struct State {
    bool started = false;
    bool have_cmd = false;
    std::array<double, kMaxJoints> cmd_rad{};  // the last command (the controller's answer)
    int64_t last_t_ns = 0;
    CurrentReading reading{};
    ImuState imu;
    TorqueState torque;
    MotionState motion;
    RampState ramp;
    SumState sums;
    PushState push;
    FallTest fall;  // update_fall
    RelearnState relearn;
  };

  // One cycle's steps, in the order step() runs them.
  void check_inputs(const SensorFrame& in, int64_t t_ns, Estimate& out);
  void update_imu(const SensorFrame& in, double dt_s, Estimate& out);
  void update_gravity(const SensorFrame& in, const JointCommand& last_cmd, double dt_s,
                      Estimate& out);
  void update_own_motion(double dt_s);
  void update_currents(Estimate& out);
  void update_fall(double dt_s, Estimate& out);
  void detect(int64_t t_ns, double dt_s, Estimate& out);
  void update_baselines(int64_t t_ns, const Estimate& out);
  void update_relearn(int64_t t_ns, const Estimate& out);
  void restart_relearn_window();
  void write_outputs(Estimate& out) const;
  // detect()'s steps.
  void update_sums(double dt_s, Estimate& out);
  void update_ramp_fit();
  bool onset_seen(const Estimate& out) const;
  bool onset_statistic_below() const;
  void start_push(int64_t t_ns, Estimate& out);
  void accumulate_window(int64_t t_ns, double dt_s);
  void classify();
  bool foot_slipped() const;
  void track_end(double dt_s);

  EstimatorConfig cfg_{};
  std::shared_ptr<const model::RobotModel> model_;
  model::RobotData data_;
  CurrentConverter conv_;
  StandingBaseline base_i_, base_raw_, base_r_;
  RampShape ramp_shape_{};
  // The magnitude regression of cfg_.controller (TrainedParams::magnitude_for), picked at init.
  TrainedParams::MagnitudeRows magnitude_{};
  model::InertialTorque inertial_;
  State st_{};
};

}  // namespace poise::est
