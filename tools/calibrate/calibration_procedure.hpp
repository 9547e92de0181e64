#pragma once
// poise-calibrate's procedure (docs/robot-setup.md, "Calibration"): what it asks of the robot,
// what it measures and what it concludes. The robot is a Rig: the real one (a person does what
// each step asks, the drivers read the boards) or the simulator (the rig does it: lifts the
// robot into a stand, tilts the stand, switches the servos' supply). Start-up code: allocates,
// blocks, prints.
//
// Steps, in order:
//  1. zero offsets: robot in its stand, servo supply off, board on: each channel's mean count
//     (+ 0.5, the ADC's floor) is its offset, the spread its noise;
//  2. torque constants: servos on, stand level; the legs hold a sequence of poses in which the
//     model's gravity torque on each sensed joint varies; per channel, current against
//     |gravity torque| is a line I = idle + |tau|/K;
//  3. IMU mounting: the stand (or the robot lying on the floor) in five orientations; gravity in
//     the board's axes against the model's "up" in the imu link's frame (calibration_fit.hpp);
//  4. servo signs: the stand tilted, each joint moved by ±delta; the current channels' change
//     against the model's prediction for the description's sign and for the reverse.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "drivers/io/robot_io.hpp"
#include "drivers/io/sensor_frame.hpp"
#include "estimators/model/robot_model.hpp"
#include "tools/calibrate/calibration_fit.hpp"

namespace poise::calib {

// Where the robot must be for a step.
struct Situation {
  bool servo_power = true;
  std::array<double, 3> stand_rpy_rad{};  // the pelvis's orientation in the stand (URDF rpy)
  std::string instruction;                // what a person does on the real robot
};

class Rig {
 public:
  virtual ~Rig() = default;
  // Puts the robot where s says (the simulator), or asks for it and waits (the real robot).
  virtual void prepare(const Situation& s) = 0;
  // One loop period: sends cmd, waits a period, reads the sensors into out.
  virtual void cycle(const JointCommand& cmd, SensorFrame& out) = 0;
  virtual double period_s() const = 0;
};

struct ProcedureOptions {
  double ramp_s = 0.3;     // from one pose to the next
  double settle_s = 0.7;   // then still, before measuring
  double measure_s = 0.5;  // averaged
  double offset_s = 1.0;   // the zero-offset step's averaging
  double sign_delta_rad = 0.15;
  // Refusals: a fit this uncertain is not written.
  double max_k_rel_se = 0.02;   // K's standard error relative to K
  double min_r_squared = 0.99;  // of the current-torque line
  double min_torque_span_Nm = 0.05;  // a channel whose |tau| spans less is not fitted (nominal K kept)
  double max_offset_noise_counts = 3.0;  // a zero reading that spreads more is not at zero current
  double max_offset_zero_share = 0.5;  // a larger share of zero counts: the reading sits at the ADC floor
  double max_imu_residual_mps2 = 0.3;
  // Without measured joint angles, the servos' compliance is fitted within [0, this].
  double max_compliance_rad_per_Nm = 0.1;
  bool use_joint_feedback = true;  // false: ignore the driver's angles, as on the SSC-32
};

struct ChannelResult {
  int channel = 0;
  std::string joint, short_name;
  double offset_counts = 0.0, noise_counts = 0.0, zero_share = 0.0;
  bool at_floor = false;       // reads 0 at zero current: the offset is at most half a count
  int clipped_poses = 0;       // poses left out of the fit: the channel read them as 0
  bool fitted = false;         // K and idle fitted (else the description's nominal values)
  std::string not_fitted_why;  // why not, when not
  double K_Nm_per_A = 0.0, idle_A = 0.0;
  LineFit line;                // current (A) against |gravity torque| (N·m)
  double k_rel_se = 0.0;
  std::string refused;         // why this channel's result cannot be trusted ("" = fine)
};

struct SignResult {
  std::string joint;
  bool checked = false;
  std::string why;          // unchecked: why; checked: "" or "reversed"
  double agreement = 0.0;   // measured change · predicted change / |predicted|² (1: as described;
                            // accepted within 0.5 .. 2.5, below -0.5 reversed)
  double predicted_A = 0.0; // |predicted change| summed over channels
};

struct CalibrationResult {
  std::vector<ChannelResult> channels;
  MountFit imu;
  int imu_poses = 0;
  std::string imu_refused;
  std::vector<SignResult> signs;
  bool measured_angles = false;               // step 2 used the driver's joint angles
  double servo_compliance_rad_per_Nm = 0.0;   // else: the servos' sag under load, fitted,
  double servo_play_rad = 0.0;                // and their lag with the load's sign (play, dead band)
  bool trusted() const;  // nothing refused
  std::string first_refusal() const;
};

// Runs the four steps on the rig. Prints each step's progress to stderr.
CalibrationResult run_calibration(const model::RobotModel& model, Rig& rig,
                                  const ProcedureOptions& opt);

// The calibration file the robot YAML's `calibration:` key names (model::apply_calibration_file
// reads it): only what was measured and trusted.
std::string calibration_yaml(const model::RobotModel& model, const CalibrationResult& r);
// The measurement in full (fits, residuals, refusals), for reports and tests.
std::string calibration_json(const model::RobotModel& model, const CalibrationResult& r);

}  // namespace poise::calib
