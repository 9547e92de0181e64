#pragma once
// What the simulator needs from the robot description (config/robots/<robot>/<robot>.yaml): the
// joint order, the SSC-32 pulse calibration, the current-sense channel map and calibration, the
// standing pose and the names of the root, IMU and foot links. Geometry and masses come from
// the URDF that the YAML names. Taken from the robot model (estimators/model), which is the one
// reader of that YAML, so that the simulator and the controller cannot read it differently.

#include <string>
#include <vector>

#include "drivers/io/servo_pulse.hpp"

namespace poise::model {
struct RobotModel;
}  // namespace poise::model

namespace poise::sim {

struct RobotJointYaml {
  std::string name;
  std::string short_name;
  int servo_channel = 0;
  ServoPulseMap pulse;  // RobotModel::servo_map: calibration, sign and offset
};

struct RobotYaml {
  std::string file;       // the YAML's path, for messages
  std::string urdf_path;  // resolved against the YAML's folder
  std::string root_link, imu_link, left_foot, right_foot;
  double neutral_us = 1500.0, us_per_rad = 636.62;  // the servos' nominal pulse scale
  std::vector<RobotJointYaml> joints;  // the description's joint order
  // Current sensing: channel k measures joints[channel_joint[k]].
  std::vector<int> channel_joint;
  int adc_bits = 10;
  double vref_V = 5.0, gain_V_per_V = 20.0, shunt_ohm = 0.08;
  double filter_tau_s = 0.047, torque_constant_Nm_per_A = 0.69, idle_A = 0.005;
  std::vector<double> standing_q_rad;  // joints' order; joints not named in the pose are 0

  int joint_index(const std::string& name) const;  // -1 if unknown
};

// The simulator's view of a loaded robot model. Throws ConfigError when the model lacks what
// the simulator needs (an IMU link; current channels numbered 0 .. n-1). Not RT-safe.
RobotYaml robot_yaml_from_model(const model::RobotModel& m);
// load_robot_model(path), then robot_yaml_from_model. Throws ConfigError(file, field, reason)
// on a missing file, a missing or malformed field, an unknown joint in the channel map or the
// pose, or a URDF the model refuses. Not RT-safe.
RobotYaml load_robot_yaml(const std::string& path);

}  // namespace poise::sim
