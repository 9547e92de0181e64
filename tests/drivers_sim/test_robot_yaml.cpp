// The simulator's view of the robot description comes from the robot model's loader: the same
// values the simulator used to read from the YAML itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "drivers/sim/robot_yaml.hpp"
#include "rt/config_error.hpp"

namespace poise::sim {
namespace {

const std::string kDir = std::string(POISE_SOURCE_DIR) + "/config/robots/tigerbot";

TEST(RobotYaml, shipped_tigerbot_gives_the_simulator_its_joints_channels_and_calibration) {
  const RobotYaml r = load_robot_yaml(kDir + "/tigerbot.yaml");
  EXPECT_EQ(r.file, kDir + "/tigerbot.yaml");
  EXPECT_EQ(std::filesystem::path(r.urdf_path).filename(), "tigerbot.urdf");
  EXPECT_TRUE(std::filesystem::exists(r.urdf_path));
  EXPECT_EQ(r.root_link, "pelvis");
  EXPECT_EQ(r.imu_link, "imu");
  EXPECT_EQ(r.left_foot, "l_foot");
  EXPECT_EQ(r.right_foot, "r_foot");
  EXPECT_DOUBLE_EQ(r.neutral_us, 1500.0);
  EXPECT_DOUBLE_EQ(r.us_per_rad, 636.62);
  EXPECT_DOUBLE_EQ(r.joints[0].pulse.min_us, 500.0);
  EXPECT_DOUBLE_EQ(r.joints[0].pulse.max_us, 2500.0);
  ASSERT_EQ(r.joints.size(), 13u);
  EXPECT_EQ(r.joints[0].name, "l_hip_yaw");
  EXPECT_EQ(r.joints[0].servo_channel, 16);
  EXPECT_EQ(r.joints[8].name, "r_hip_pitch");
  EXPECT_EQ(r.joints[8].short_name, "RH");
  EXPECT_EQ(r.joints[8].pulse.sign, -1);
  EXPECT_EQ(r.joints[8].servo_channel, 2);
  EXPECT_EQ(r.joints[12].name, "waist_yaw");
  ASSERT_EQ(r.channel_joint.size(), 11u);
  EXPECT_EQ(r.channel_joint[0], r.joint_index("l_ankle_pitch"));
  EXPECT_EQ(r.channel_joint[2], r.joint_index("l_knee"));
  EXPECT_EQ(r.channel_joint[10], r.joint_index("waist_yaw"));
  EXPECT_EQ(r.adc_bits, 10);
  EXPECT_DOUBLE_EQ(r.vref_V, 5.0);
  EXPECT_DOUBLE_EQ(r.gain_V_per_V, 20.0);
  EXPECT_DOUBLE_EQ(r.shunt_ohm, 0.08);
  EXPECT_DOUBLE_EQ(r.filter_tau_s, 0.047);
  EXPECT_DOUBLE_EQ(r.torque_constant_Nm_per_A, 0.69);
  EXPECT_DOUBLE_EQ(r.idle_A, 0.005);
  ASSERT_EQ(r.standing_q_rad.size(), 13u);
  EXPECT_DOUBLE_EQ(r.standing_q_rad[static_cast<size_t>(r.joint_index("l_knee"))], 0.50);
  EXPECT_DOUBLE_EQ(r.standing_q_rad[static_cast<size_t>(r.joint_index("r_ankle_pitch"))], -0.25);
  EXPECT_DOUBLE_EQ(r.standing_q_rad[static_cast<size_t>(r.joint_index("waist_yaw"))], 0.0);
}

// A copy of the shipped description with one line replaced, next to a copy of its URDF.
std::string variant(const std::string& from, const std::string& to) {
  const auto dir = std::filesystem::temp_directory_path() / "poise_robot_yaml_test";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kDir + "/tigerbot.urdf", dir / "tigerbot.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(kDir + "/tigerbot.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const auto path = dir / "tigerbot.yaml";
  std::ofstream(path) << text;
  return path.string();
}

std::string field_of_error(const std::string& path) {
  try {
    load_robot_yaml(path);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    return e.field();
  }
  ADD_FAILURE() << "no ConfigError for " << path;
  return "";
}

TEST(RobotYaml, what_the_simulator_needs_is_required_and_named) {
  EXPECT_EQ(field_of_error(variant("imu_link: imu", "")), "imu_link");
  EXPECT_EQ(field_of_error(variant("  us_per_rad: 636.62", "  us_per_rad: -1")),
            "servo.us_per_rad");
  EXPECT_EQ(field_of_error(variant("  min_us: 500\n", "")), "servo.min_us");
  EXPECT_EQ(field_of_error(variant("  idle_A: 0.005\n", "")), "current_sense.idle_A");
  EXPECT_EQ(
      field_of_error(variant("{channel: 10, joint: waist_yaw}", "{channel: 12, joint: waist_yaw}")),
      "current_sense.channels[10].channel");
  std::filesystem::remove_all(std::filesystem::temp_directory_path() / "poise_robot_yaml_test");
}

}  // namespace
}  // namespace poise::sim
