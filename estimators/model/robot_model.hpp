#pragma once
// The robot as the in-loop model sees it: built once from the robot YAML and the URDF it names
// (load_robot_model), then constant. Everything that runs per cycle takes `const RobotModel&`
// and a RobotData (robot_data.hpp) sized from it.
//
// This is the one reader of the robot description: the simulator, the hardware drivers, the
// estimator, the policy and the tools each take their view of the robot from a RobotModel
// (robot_yaml_from_model, ssc32_config_from_model, policy_joints, the estimator config's robot
// part), so none can read the files by other rules.
//
// Joint order: the order of the YAML's `joints:` list (for TigerBot: left leg hip yaw → ankle
// roll, right leg likewise, waist yaw). Every vector of joint values (q_rad, tau_Nm, ...) is
// in this order; look indices up by name with joint_index() once, at start-up.
//
// Joint limits: one per joint, Joint::lower_rad..upper_rad: the URDF's limits within the angles
// the servo's pulse range reaches (derived at load). Every stage limits to it; the pipeline's
// output limiter applies it last, so no driver ever has to clamp an angle.

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/io/servo_pulse.hpp"
#include "estimators/model/dh_table.hpp"
#include "estimators/model/pose.hpp"

namespace poise::model {

inline constexpr int kLeft = 0;
inline constexpr int kRight = 1;
// The six joints of a leg, hip to foot: the one leg-joint ordering (Leg::q, the policy's leg
// slots, the estimator's channel roles all index by it).
enum LegJoint : int { kHipYaw = 0, kHipRoll, kHipPitch, kKnee, kAnklePitch, kAnkleRoll };
inline constexpr int kLegJoints = 6;
// "hip_yaw", "hip_roll", ... (l_/r_ + this is TigerBot's URDF joint name).
const char* leg_joint_name(int leg_joint);

using LegAngles = std::array<double, kLegJoints>;

struct Link {
  std::string name;
  int parent = -1;         // index into RobotModel::links; -1 for the root
  std::string joint_name;  // the URDF joint from the parent ("" for the root)
  int q = -1;              // index into q for a revolute joint, -1 for fixed
  Pose X_parent_joint;     // the joint's origin in the parent link's frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();  // joint axis in the joint (= child) frame
  double mass_kg = 0.0;
  Eigen::Vector3d com_L = Eigen::Vector3d::Zero();      // centre of mass in the link frame
  Eigen::Matrix3d inertia_L = Eigen::Matrix3d::Zero();  // about the COM, link-frame axes
  // Fast paths for forward kinematics (derived at load): the origin has no rotation; the axis
  // is ±x, ±y or ±z (axis_k = 0, 1, 2; -1 for a general axis) with axis_sign = ±1.
  bool origin_is_translation = false;
  int axis_k = -1;
  double axis_sign = 1.0;
  int subtree_end = 0;  // links [this, subtree_end) are this link and its descendants
  double subtree_mass_kg = 0.0;
};

struct Joint {
  std::string name;        // URDF name
  std::string short_name;  // thesis name: LLR, LAR, LH, LK, LAL, ...
  int link = -1;           // the URDF child link it moves
  // The joint's limits: the URDF's, within the angles the servo's pulse range [servo.min_us,
  // servo.max_us] reaches at this joint's sign and offset. TigerBot's knee: URDF -0.1..2.2 rad,
  // but the servo's 180 degrees about its neutral reach 1.5708 rad at offset 0, so -0.1..1.5708.
  double lower_rad = 0.0, upper_rad = 0.0;
  double urdf_lower_rad = 0.0, urdf_upper_rad = 0.0;  // the URDF's, for reports
  double effort_Nm = 0.0, velocity_rad_s = 0.0;
  int servo_channel = -1;   // SSC-32 channel
  int sign = 1;             // servo direction relative to the URDF angle
  double offset_rad = 0.0;  // servo calibration offset
  int leg = -1;             // kLeft, kRight, or -1 (waist)
  int leg_joint = -1;       // LegJoint within its leg, -1 (waist)
};

// A servo the controller does not move but holds at a fixed pulse (arms, neck).
struct HeldServo {
  std::string name;
  int servo_channel = 0;
  int pulse_us = 1500;
};

// One 6-DOF leg with the structure Ali et al.'s closed-form IK needs: the three hip axes (z, x,
// y of the pelvis at the zero pose) meet at the hip centre, the knee and ankle pitch axes are
// parallel to the hip pitch axis, thigh and shin hang straight down (-z), and the ankle pitch
// and roll axes meet at the ankle centre, which is the foot link's frame origin.
struct Leg {
  std::string foot_link;
  int foot = -1;                                       // link index
  std::array<int, kLegJoints> q{};                     // joint indices, hip to foot
  std::array<int, kLegJoints> link{};                  // the link each joint moves
  Eigen::Vector3d p_PH = Eigen::Vector3d::Zero();      // hip centre in the pelvis frame
  double thigh_m = 0.0;                                // hip centre to knee axis
  double shin_m = 0.0;                                 // knee axis to ankle centre
  Eigen::Vector3d p_F_sole = Eigen::Vector3d::Zero();  // sole centre in the foot frame
  double sole_length_m = 0.0, sole_width_m = 0.0;       // the sole box's x and y sizes
  DhTable dh;
};

// One current-sense channel: where it sits and what it measures. The calibration values are
// the description's nominal `current_sense:` ones (offset 0) until a calibration file (the
// robot YAML's `calibration:`, written by poise-calibrate) gives this channel's measured ones.
struct CurrentChannel {
  int channel = 0;  // = its place in current_channels (the board's frame order)
  int joint = -1;   // index into joints
  double offset_counts = 0.0;  // ADC reading at zero current. Unit: [counts]
  double noise_counts = 0.0;   // one sigma at zero current; 0: not measured. Unit: [counts]
  double torque_constant_Nm_per_A = 0.69;  // K: |tau| = K (I - idle_A)
  double idle_A = 0.005;                   // the servo's draw at rest with no load
  bool offset_measured = false;            // offset_counts and noise_counts from the file
  bool torque_fitted = false;              // K and idle_A from the file (else nominal)
};

// The servos' pulse mapping, the same for every joint (robot YAML `servo:`):
// pulse_us = neutral_us + sign * us_per_rad * (q_rad - offset_rad), within [min_us, max_us].
struct ServoCalibration {
  double neutral_us = 1500.0;
  double us_per_rad = 636.62;
  double min_us = 500.0, max_us = 2500.0;
};

// The current-sense chain's nominal values, the same for every channel (robot YAML
// `current_sense:`); the estimator YAML may override them per channel.
struct CurrentSenseCalibration {
  int adc_bits = 10;
  double vref_V = 5.0;
  double gain_V_per_V = 20.0;
  double shunt_ohm = 0.08;
  double filter_tau_s = 0.047;  // the RC low-pass before the ADC
  double torque_constant_Nm_per_A = 0.69;
  double idle_A = 0.005;  // a servo's supply current at rest
};

struct RobotModel {
  std::string yaml_path, urdf_path;
  std::string robot_name;
  std::vector<Link> links;    // topological: a parent comes before its children; 0 = root
  std::vector<Joint> joints;  // the q order
  std::vector<HeldServo> held_servos;
  std::array<Leg, 2> legs;    // kLeft, kRight
  int imu_link = -1;
  double mass_kg = 0.0;
  double height_m = 0.0;                             // sole to the highest geometry, zero pose
  std::vector<CurrentChannel> current_channels;      // in the order the board sends them
  ServoCalibration servo;
  CurrentSenseCalibration current_sense;
  std::map<std::string, std::vector<double>> poses;  // named poses, full q vectors
  // The IMU board's mounting: its axes (gyro and accelerometer) in the imu link's frame,
  // v_I = R_IS · v_S. Identity until a calibration file measures it.
  Eigen::Matrix3d R_IS = Eigen::Matrix3d::Identity();
  std::string calibration_path;  // the calibration file read, "" if none

  int nq() const { return static_cast<int>(joints.size()); }
  // -1 if absent. Not RT (string compare); look indices up once.
  int joint_index(std::string_view name) const;
  int joint_index_by_short_name(std::string_view short_name) const;
  int link_index(std::string_view name) const;
  // The named pose's q vector; throws ConfigError if the YAML has no such pose.
  const std::vector<double>& pose(const std::string& name) const;
  const std::vector<double>& standing() const { return pose("standing"); }
  // Joint j's angle ↔ pulse mapping (servo calibration, sign, offset). The SSC-32 driver and
  // the simulated servos both pulse through it.
  ServoPulseMap servo_map(int j) const;
};

// Reads the YAML at yaml_path and the URDF it names (relative to the YAML's folder), validates
// every cross reference and the leg structure, and derives the DH tables. Throws ConfigError
// (file, element, reason) on any problem. Not RT.
RobotModel load_robot_model(const std::string& yaml_path);

// The robot's measured calibration (config/robots/<robot>/<robot>_calibration.yaml, written by
// poise-calibrate, named by the robot YAML's `calibration:` key) applied to a model built from
// the description: per-channel offset, noise, K and idle current, and the IMU's mounting.
// load_robot_model calls it when the YAML names a file; poise-calibrate calls it to check what
// it wrote. Every channel must name the joint the description senses there; unknown keys,
// a wrong robot name or a value out of range are ConfigError(file, field, reason). Not RT.
void apply_calibration_file(RobotModel& m, const std::string& path);

// URDF rpy (rad; R = Rz(yaw) Ry(pitch) Rx(roll)) to a rotation and back (pitch in [-pi/2, pi/2]).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad);
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

}  // namespace poise::model
