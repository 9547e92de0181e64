#pragma once
// One campaign trial: the simulated robot in lockstep, the current-based estimator and the
// IMU-only detector side by side on the same frames, and a controller closing the loop, run
// cycle by cycle. A pushed trial has one push; a quiet trial has none (false alarms).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "drivers/sim/sim_config.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimator_config.hpp"
#include "rt/pipeline/sensor_health.hpp"
#include "tools/campaign/campaign_config.hpp"
#include "tools/mpi/mpi_session.hpp"

namespace poise::campaign {

struct TrialSpec {
  int index = 0;
  uint64_t seed = 1;  // the simulator's seed (sensor noise, IMU errors)
  bool quiet = false;
  int region = 0;           // 1..10
  int magnitude_class = 0;  // 1..3
  double magnitude_Nm = 0;  // requested peak torque about the feet
  double from_deg = 0;      // where the push comes from (0 front, 90 left)
  double duration_s = 0.1;
  double t_push_s = 1.0;
  std::array<double, 3> offset_m{};  // the push point's offset within its region (link frame)
  double length_s = 2.5;
  std::string controller = "hold";
  bool record = false;  // keep the time series (plots)
  bool operator==(const TrialSpec&) const = default;
};

// One cycle of the recorded series (thesis Figs 13.2–13.9): counts over the standing baseline.
struct SeriesPoint {
  double t_s = 0;
  std::vector<double> counts_over;    // per channel
  std::vector<double> supply_counts;  // per channel: the true supply current (sim), in counts
  double sagittal_counts = 0, coronal_counts = 0, sagittal_dif = 0, coronal_dif = 0;
  double sagittal_Nm = 0, coronal_Nm = 0;
  double pitch_rate = 0, roll_rate = 0;
  double detection_Nm = 0;  // the current detector's statistic (over its floor)
  double imu_ratio = 0;     // the IMU detector's statistic, in units of its threshold
  double imu_sagittal_Nm = 0, imu_coronal_Nm = 0;  // the IMU-only estimate's torques
  // The capture step's view and the simulator's truth, in the ground frame of the standing robot
  // (origin midway between the soles before the push, x forward, y left). Unit: [m].
  int state = 0;                     // BalanceState
  double cp_x = 0, cp_y = 0;         // the controller's capture point (0 without a step)
  double true_cp_x = 0, true_cp_y = 0;  // the true centre of mass + its velocity / ω
  double com_x = 0, com_y = 0;          // the true centre of mass over the floor
  double foot_x[2] = {0, 0}, foot_y[2] = {0, 0}, foot_z[2] = {0, 0};  // sole centres, true
  unsigned feet_on = 0;                 // bit 0 left, bit 1 right on the floor
  bool operator==(const SeriesPoint&) const = default;
};

struct DetectorOutcome {
  bool detected = false;
  double latency_ms = 0;  // onset − push start
  int false_alarms = 0;   // onsets in quiet standing (before the push, or in a quiet trial)
  int8_t sagittal_dir = 0, coronal_dir = 0;
  bool operator==(const DetectorOutcome&) const = default;
};

// Every field is carried between MPI ranks by trial_wire.cpp: a new one goes there too.
struct TrialResult {
  TrialSpec spec;
  bool sim_fault = false;
  std::string fault_where;
  bool fallen = false;
  double max_tilt_deg = 0;
  double true_Nm = 0;  // what the sim applied (its push log)
  double quiet_s = 0;  // standing time in which a detection is a false alarm

  DetectorOutcome current, imu;
  // The first time after the push's start at which a sensed servo's true supply current had
  // moved by one ADC count (no filter, no noise): what no current-based detector can beat.
  // -1: never within the trial. Unit: [ms]
  double supply_bound_ms = -1;
  bool classified = false;
  // After the push's detection, further onsets of the current detector (the answer to the push,
  // a rebound: each is one more event for whoever listens), and how many of them were kept as
  // pushes at their classification (not withdrawn, not a foot slip).
  int extra_onsets = 0, extra_events = 0;
  // Each extra onset's classification: ms after the push's start, the estimated N·m (0 when
  // withdrawn or a slip) and whether it was kept.
  struct Extra {
    double t_ms = 0, est_Nm = 0;
    bool kept = false;
    bool operator==(const Extra&) const = default;
  };
  std::vector<Extra> extras;
  int rule_region = 0, lda_region = 0, reported_region = 0;
  double est_Nm = 0;
  int est_class = 0;
  // The IMU-only estimate's push torque about the feet and class at its classification
  // (ImuOnlyDetector::classified), for the push's detection; 0 when it never classified it.
  double imu_est_Nm = 0;
  int imu_est_class = 0, imu_region = 0;
  // The answer's timeline, ms after the push's start (-1: never): the controller's first
  // countering (a pose under way) and the simulator's first fallen verdict.
  double counter_ms = -1, fall_ms = -1;
  bool saturated = false;  // a channel reached full scale in the window
  bool slip = false;
  double ankle_sum_peak_Nm = 0;
  double window_gyro_peak_radps = 0;
  std::vector<double> features;  // PushFeatures::to_vector, for training
  std::array<double, est::kMagnitudeInputs> magnitude_inputs{};  // PushFeatures::magnitude_inputs
  double quiet_peak_imu = 0;         // the IMU statistic's quiet peak, in units of its threshold
  double quiet_peak_current_Nm = 0;  // the current statistic's quiet peak
  double quiet_peak_current_roll_Nm = 0;  // kRampFit's roll statistic's quiet peak
  // kRampFit's onset directions: each one's quiet peak; and the channels' fitted changes when
  // the pitch or roll norm first crossed its threshold after the push began (what --train
  // learns the directions from), unit length. [N·m]
  std::vector<double> quiet_peak_direction_Nm, onset_change;
  // SensorHealth on the same (healthy) frames, after the estimator's learning time: any verdict
  // is a false one. The cycles with one, their bits, and the noise tests' peaks as a fraction of
  // their bounds (1: a verdict).
  int health_verdict_cycles = 0;
  uint32_t health_bits = 0;
  double health_current_noise_peak = 0, health_imu_noise_peak = 0;
  double health_current_sigma_peak = 0;  // the current's second noise test (its noise's sigma)
  double health_limp_spell_peak_s = 0;  // the limp test's longest spell (limp at limp_hold_s)
  std::vector<SeriesPoint> series;
  // For --sweep impulse (impulse_sweep.hpp): the base's tilt from the simulator's truth, against
  // its pre-push value, in the base's own frame (sim::BaseSwing: a turn about the vertical is no
  // tilt). The first swing is the largest excursion; a second swing is an excursion the other way
  // beyond max(sweep_swing_deg, 20 % of the first). end_turn_deg: how far the robot turned about
  // the vertical by the end (positive to its left; a step can land it facing elsewhere).
  double first_swing_deg = 0, second_swing_deg = 0, end_tilt_deg = 0, end_turn_deg = 0;
  bool second_swing = false;
  int final_state = 0;  // BalanceState at the end
  // How long the controller had been standing (BalanceState::kStanding) at the end; 0 when it
  // was not. Unit: [s]
  double standing_s = 0;
  // Capture steps: how many the controller took, and for the first one the times from
  // the push's start to the decision (transition to stepping), to the command's placement
  // (stepping -> landing) and to the stepping foot's first floor contact after lift-off (the
  // simulator's contacts). -1: none. At the end: both feet on the floor, and the soles' centres
  // within 1 cm of their standing distance apart (the standing stance).
  int steps = 0;
  double step_decision_ms = -1, step_placed_ms = -1, step_touchdown_ms = -1;
  bool feet_down_at_end = false, stance_at_end = false;
  double feet_apart_error_m = 0;
  bool returned_to_standing =
      false;  // survived, state standing, tilt back within 1°, no second swing
  // How often the estimator learned its standing baseline again in a new stance
  // (baseline.relearn), and how often it refused a window.
  int baseline_relearned = 0, baseline_relearn_refused = 0;
  double baseline_relearn_shift_Nm = 0;  // the last relearning's largest channel move
  double baseline_relearn_ms = -1;  // the first relearning, ms after the push's start (-1: none)
  bool operator==(const TrialResult&) const = default;
};

struct TrialContext {
  sim::SimConfig sim;
  est::EstimatorConfig est;
  std::shared_ptr<const model::RobotModel> model;
  CampaignConfig campaign;
  // Under mpirun (active): run_trials spreads the trials over the ranks. nullptr: one process.
  const MpiSession* mpi = nullptr;
  // poised's SensorHealth, judged on every trial's frames (health_verdict_cycles).
  rt::HealthConfig health;
  rt::HealthChannels health_channels;
};

// Called once a cycle with the simulator after its physics step (the step figure's frames).
using TrialHook = std::function<void(double t_s, const sim::SimRobot& robot)>;

// Not RT (allocates the simulator). Never throws for what happens in the trial (faults are in
// the result); throws ConfigError only for an unusable spec.
TrialResult run_trial(const TrialContext& ctx, const TrialSpec& spec, const TrialHook& hook = {});

}  // namespace poise::campaign
