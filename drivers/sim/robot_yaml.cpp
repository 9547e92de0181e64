#include "drivers/sim/robot_yaml.hpp"

#include "rt/yaml_fields.hpp"

namespace poise::sim {

int RobotYaml::joint_index(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

RobotYaml load_robot_yaml(const std::string& path) {
  const yaml::Fields root = yaml::Fields::load(path);
  RobotYaml r;
  r.file = path;
  r.urdf_path = root.file_path("urdf");
  r.root_link = root.get<std::string>("root_link");
  r.imu_link = root.get<std::string>("imu_link");
  const yaml::Fields feet = root.map("feet");
  r.left_foot = feet.get<std::string>("left");
  r.right_foot = feet.get<std::string>("right");

  const yaml::Fields servo = root.map("servo");
  r.neutral_us = servo.get<double>("neutral_us");
  r.us_per_rad = servo.positive("us_per_rad");
  r.min_us = servo.get<double>("min_us");
  r.max_us = servo.get<double>("max_us");

  const yaml::Fields joints = root.list("joints", 1);
  for (size_t i = 0; i < joints.size(); ++i) {
    const yaml::Fields f = joints[i];
    RobotJointYaml j;
    j.name = f.get<std::string>("name");
    f.opt("short", j.short_name);
    j.servo_channel = f.get<int>("servo_channel");
    j.sign = f.get<double>("sign");
    f.opt("offset_rad", j.offset_rad);
    if (j.sign != 1.0 && j.sign != -1.0) f.fail("sign", "must be 1 or -1");
    if (r.joint_index(j.name) >= 0) f.fail("name", "repeats " + j.name);
    r.joints.push_back(j);
  }

  const yaml::Fields cs = root.map("current_sense");
  r.adc_bits = cs.get<double>("adc_bits");
  r.vref_V = cs.get<double>("vref_V");
  r.gain_V_per_V = cs.get<double>("gain_V_per_V");
  r.shunt_ohm = cs.get<double>("shunt_ohm");
  r.filter_tau_s = cs.get<double>("filter_tau_s");
  r.torque_constant_Nm_per_A = cs.get<double>("torque_constant_Nm_per_A");
  r.idle_A = cs.get<double>("idle_A");
  const yaml::Fields chans = cs.list("channels", 1);
  r.channel_joint.assign(chans.size(), -1);
  for (size_t i = 0; i < chans.size(); ++i) {
    const yaml::Fields f = chans[i];
    const int ch = f.integer("channel", 0, static_cast<int>(chans.size()) - 1);
    const auto jn = f.get<std::string>("joint");
    if (r.channel_joint[ch] >= 0) f.fail("channel", "is used twice");
    const int j = r.joint_index(jn);
    if (j < 0) f.fail("joint", "names no joint in 'joints': " + jn);
    r.channel_joint[ch] = j;
  }

  r.standing_q_rad.assign(r.joints.size(), 0.0);
  root.map("poses").map("standing").each([&](const std::string& jn, const yaml::Fields& v) {
    const int j = r.joint_index(jn);
    if (j < 0) v.fail("", "names no joint in 'joints'");
    r.standing_q_rad[j] = v.value<double>();
  });
  return r;
}

}  // namespace poise::sim
