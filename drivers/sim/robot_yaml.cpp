#include "drivers/sim/robot_yaml.hpp"

#include "estimators/model/robot_model.hpp"
#include "rt/config_error.hpp"

namespace poise::sim {

int RobotYaml::joint_index(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

RobotYaml robot_yaml_from_model(const model::RobotModel& m) {
  RobotYaml r;
  r.file = m.yaml_path;
  r.urdf_path = m.urdf_path;
  r.root_link = m.links.front().name;
  if (m.imu_link < 0)
    throw ConfigError(m.yaml_path, "imu_link", "is missing (the simulator's IMU)");
  r.imu_link = m.links[static_cast<size_t>(m.imu_link)].name;
  r.left_foot = m.legs[model::kLeft].foot_link;
  r.right_foot = m.legs[model::kRight].foot_link;

  r.neutral_us = m.servo.neutral_us;
  r.us_per_rad = m.servo.us_per_rad;
  for (int j = 0; j < m.nq(); ++j) {
    const model::Joint& mj = m.joints[static_cast<size_t>(j)];
    r.joints.push_back({mj.name, mj.short_name, mj.servo_channel, m.servo_map(j)});
  }

  const model::CurrentSenseCalibration& cs = m.current_sense;
  r.adc_bits = cs.adc_bits;
  r.vref_V = cs.vref_V;
  r.gain_V_per_V = cs.gain_V_per_V;
  r.shunt_ohm = cs.shunt_ohm;
  r.filter_tau_s = cs.filter_tau_s;
  r.torque_constant_Nm_per_A = cs.torque_constant_Nm_per_A;
  r.idle_A = cs.idle_A;
  // The simulated board sends the channels in the model's order (0 .. n-1, checked there).
  for (const model::CurrentChannel& c : m.current_channels) r.channel_joint.push_back(c.joint);
  r.standing_q_rad = m.standing();
  return r;
}

RobotYaml load_robot_yaml(const std::string& path) {
  return robot_yaml_from_model(model::load_robot_model(path));
}

}  // namespace poise::sim
