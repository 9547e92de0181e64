#pragma once
// Everything the simulated robot is built from: the robot YAML (and through it the URDF), the
// physics, the servo, current, sensing-chain and IMU models, the push regions and presets.
// Loaded once from config/sim/<robot>_sim.yaml by load_sim_config().

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/io/sensor_frame.hpp"
#include "drivers/sim/imu_model.hpp"
#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/robot_yaml.hpp"
#include "drivers/sim/rs1270_servo.hpp"
#include "drivers/sim/sensing_chain.hpp"
#include "drivers/sim/supply_current.hpp"

namespace poise::sim {

// Where a region's push lands: a point in a body's frame. Sided regions (R9, R10) have a left
// and a right point and use the one on the side the push comes from.
struct PushRegionDef {
  bool defined = false;
  bool sagittal = true;  // which preset magnitude applies (sagittal or coronal)
  bool sided = false;
  std::string body_left, body_right;              // unsided: body_left only
  std::array<double, 3> p_left_B{}, p_right_B{};  // Unit: [m]
  double default_from_deg = 0.0;
};

struct PushPreset {
  double sagittal_Nm = 0.0;  // peak torque about the feet for sagittal regions
  double coronal_Nm = 0.0;   // ... and for coronal ones
  double duration_s = 0.1;
};

struct SimPhysics {
  double timestep_s = 0.001;   // physics step; read() advances in whole steps
  int servo_substeps = 1;      // MuJoCo steps per physics step (servo updated each)
  double foot_friction = 0.8;  // sliding friction, sole on floor
  std::array<double, 2> contact_solref{0.005, 1.0};
  double joint_armature_kgm2 = 0.001;  // the servo rotor reflected through its gears
  double joint_frictionloss_Nm = 0.0;  // MuJoCo frictionloss (the servo model has gear friction)
  double joint_damping_Nms = 0.0;
};

// Lockstep: read(t) runs the physics up to t, however long that takes (deterministic).
// Real time: read(t) runs at most realtime_max_catchup_s of physics; a caller that fell further
// behind loses that time (counted in SimRobot::realtime_slip_s()), so read never blocks long.
enum class SimMode { kLockstep, kRealTime };

// How this simulated robot differs from its description, as a real robot does until it is
// calibrated (poise-calibrate's tests perturb these and check what it recovers). Defaults: as
// described.
struct SimAsBuilt {
  // Per current channel: the amplifier's output offset (seen at the ADC with zero current), the
  // servo's real torque constant and idle draw (0 / negative: the description's).
  std::array<double, kMaxCurrentChannels> offset_V{};
  std::array<double, kMaxCurrentChannels> torque_constant_Nm_per_A{};
  std::array<double, kMaxCurrentChannels> idle_A{};
  // The IMU board's mounting in the imu link (URDF rpy, rad): the chips measure v_S = R_ISᵀ v_I.
  std::array<double, 3> imu_mount_rpy_rad{};
  // Joints whose servo is mounted the other way round from the description's sign.
  std::vector<int> reversed_joints;
  bool has_idle(int c) const { return idle_A[static_cast<size_t>(c)] >= 0.0; }
};

struct SimConfig {
  std::string file;  // this config's path, for messages
  RobotYaml robot;
  SimPhysics physics;
  Rs1270Params servo;
  SupplyCurrentParams current;
  SensingChainParams chain;
  ImuParams imu;
  SimAsBuilt as_built;
  SimMode mode = SimMode::kLockstep;
  uint64_t seed = 1;
  double settle_s = 1.0;          // standing still before time 0, servos at the standing pose
  double fall_tilt_deg = 45.0;    // ground truth: fallen beyond this base tilt ...
  double fall_height_frac = 0.6;  // ... or with the pelvis below this fraction of standing
  double unstable_speed = 200.0;  // |qvel| above this is a numerical blow-up (rad/s or m/s)
  double realtime_max_catchup_s = 0.02;  // real-time mode: most physics one read() runs
  std::array<PushRegionDef, kPushRegions> regions{};  // index region - 1
  PushPreset soft{}, medium{};
  double push_duration_s = 0.1;  // default for numeric magnitudes
  PushShape push_shape = PushShape::kHalfSine;
};

// Not RT-safe. Reads a sim YAML and the robot YAML it names (path relative to the sim YAML).
// Throws ConfigError(file, field, reason) on anything missing, malformed or out of range.
SimConfig load_sim_config(const std::string& path);

}  // namespace poise::sim
