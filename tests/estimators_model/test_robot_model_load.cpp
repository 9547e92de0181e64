// Loading TigerBot's description: the facts docs/method.md §1 fixes, the names others rely on, and
// every kind of bad input reported as a ConfigError naming the file, the element and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "estimators/model/robot_model.hpp"
#include "rt/config_error.hpp"
#include "tigerbot_paths.hpp"

namespace poise::model {
namespace {

namespace fs = std::filesystem;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(RobotModelLoad, tigerbot_has_spec_mass_height_and_13_named_joints) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  EXPECT_NEAR(m.mass_kg, 4.31, 1e-12);
  EXPECT_NEAR(m.height_m, 0.787, 1e-12);
  ASSERT_EQ(m.nq(), 13);
  EXPECT_EQ(m.links[0].name, "pelvis");
  const char* names[] = {"l_hip_yaw",     "l_hip_roll",   "l_hip_pitch",   "l_knee",
                         "l_ankle_pitch", "l_ankle_roll", "r_hip_yaw",     "r_hip_roll",
                         "r_hip_pitch",   "r_knee",       "r_ankle_pitch", "r_ankle_roll",
                         "waist_yaw"};
  const char* shorts[] = {"LHY", "LLR", "LH", "LK",  "LAL", "LAR", "RHY",
                          "RLR", "RH",  "RK", "RAL", "RAR", "WY"};
  for (int j = 0; j < 13; ++j) {
    EXPECT_EQ(m.joints[static_cast<size_t>(j)].name, names[j]);
    EXPECT_EQ(m.joints[static_cast<size_t>(j)].short_name, shorts[j]);
    EXPECT_EQ(m.joint_index(names[j]), j);
    EXPECT_EQ(m.joint_index_by_short_name(shorts[j]), j);
    EXPECT_DOUBLE_EQ(m.joints[static_cast<size_t>(j)].effort_Nm, 3.43);
    EXPECT_DOUBLE_EQ(m.joints[static_cast<size_t>(j)].velocity_rad_s, 9.5);
  }
  EXPECT_EQ(m.joint_index("no_such_joint"), -1);
}

TEST(RobotModelLoad, legs_have_the_ik_structure_and_heavy_feet) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  for (int s : {kLeft, kRight}) {
    const Leg& L = m.legs[static_cast<size_t>(s)];
    EXPECT_DOUBLE_EQ(L.thigh_m, 0.15);
    EXPECT_DOUBLE_EQ(L.shin_m, 0.15);
    EXPECT_DOUBLE_EQ(L.p_PH.y(), s == kLeft ? 0.05 : -0.05);
    EXPECT_NEAR(L.p_F_sole.z(), -0.045, 1e-15);
    // The battery (0.25 kg) is in the foot.
    EXPECT_GT(m.links[static_cast<size_t>(L.foot)].mass_kg, 0.25);
  }
  // 21 servos of 70 g and two 0.25 kg batteries fit in 4.31 kg with room for the frame.
  EXPECT_GT(m.mass_kg, 21 * 0.070 + 2 * 0.25);
}

TEST(RobotModelLoad, current_sense_map_has_the_11_spec_channels) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  ASSERT_EQ(m.current_channels.size(), 11u);
  std::set<std::string> got;
  for (size_t i = 0; i < 11; ++i) {
    EXPECT_EQ(m.current_channels[i].channel, static_cast<int>(i));
    got.insert(m.joints[static_cast<size_t>(m.current_channels[i].joint)].short_name);
  }
  const std::set<std::string> want = {"LAL", "LAR", "LK", "LH",  "LLR", "RAL",
                                      "RAR", "RK",  "RH", "RLR", "WY"};
  EXPECT_EQ(got, want);
}

TEST(RobotModelLoad, standing_pose_bends_the_knees_and_keeps_feet_flat) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  const auto& q = m.standing();
  for (const char* side : {"l_", "r_"}) {
    const std::string s(side);
    const double hip = q[static_cast<size_t>(m.joint_index(s + "hip_pitch"))];
    const double knee = q[static_cast<size_t>(m.joint_index(s + "knee"))];
    const double ankle = q[static_cast<size_t>(m.joint_index(s + "ankle_pitch"))];
    EXPECT_GT(knee, 0.2);
    EXPECT_NEAR(hip + knee + ankle, 0.0, 1e-15);
  }
  EXPECT_THROW(m.pose("no_such_pose"), ConfigError);
}

// A scratch copy of the description that a test edits to make one thing wrong.
class BadDescription : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("poise_model_bad_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    yaml_ = read(test::tigerbot_yaml());
    urdf_ = read(test::tigerbot_dir() + "/tigerbot.urdf");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write() {
    std::ofstream(dir_ / "tigerbot.yaml") << yaml_;
    std::ofstream(dir_ / "tigerbot.urdf") << urdf_;
    return (dir_ / "tigerbot.yaml").string();
  }
  static void replace(std::string& s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
  }
  // Loads and expects a ConfigError whose file, element and reason contain the given parts.
  void expect_error(const std::string& file_part, const std::string& element_part,
                    const std::string& reason_part) {
    const std::string path = write();
    try {
      load_robot_model(path);
      FAIL() << "no ConfigError";
    } catch (const ConfigError& e) {
      EXPECT_NE(e.file().find(file_part), std::string::npos) << e.what();
      EXPECT_NE(e.field().find(element_part), std::string::npos) << e.what();
      EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
  std::string yaml_, urdf_;
};

TEST_F(BadDescription, missing_yaml_names_the_file) {
  try {
    load_robot_model((dir_ / "nope.yaml").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(e.file().find("nope.yaml"), std::string::npos);
    EXPECT_NE(e.reason().find("not found"), std::string::npos);
  }
}

TEST_F(BadDescription, malformed_yaml_names_the_line) {
  replace(yaml_, "robot: tigerbot", "robot: [tigerbot");
  expect_error("tigerbot.yaml", "line", "malformed YAML");
}

TEST_F(BadDescription, missing_urdf_is_reported_from_the_yaml) {
  replace(yaml_, "urdf: tigerbot.urdf", "urdf: missing.urdf");
  expect_error("tigerbot.yaml", "urdf", "file not found");
}

TEST_F(BadDescription, malformed_urdf_names_the_urdf) {
  replace(urdf_, "</robot>", "");
  expect_error("tigerbot.urdf", "robot", "");
}

TEST_F(BadDescription, unknown_joint_in_yaml) {
  replace(yaml_, "name: l_knee,", "name: l_knee_typo,");
  expect_error("tigerbot.yaml", "joints.l_knee_typo", "unknown joint");
}

TEST_F(BadDescription, required_joint_missing_from_yaml) {
  replace(yaml_,
          "  - {name: waist_yaw,     short: WY,  servo_channel: 8,  sign:  1, offset_rad: 0.0}\n",
          "");
  expect_error("tigerbot.yaml", "joints", "required joint waist_yaw");
}

TEST_F(BadDescription, required_leg_joint_missing_from_urdf) {
  // Make the knee fixed: the leg then has 5 revolute joints and a fixed one.
  replace(urdf_, "<joint name=\"l_knee\" type=\"revolute\">",
          "<joint name=\"l_knee\" type=\"fixed\">");
  replace(yaml_,
          "  - {name: l_knee,        short: LK,  servo_channel: 19, sign:  1, offset_rad: 0.0}\n",
          "");
  replace(yaml_, "    - {channel: 2,  joint: l_knee}          # LK\n", "");
  replace(yaml_, "    l_knee: 0.50\n", "");
  expect_error("tigerbot.urdf", "joint l_knee", "fixed");
}

TEST_F(BadDescription, unknown_joint_in_pose) {
  replace(yaml_, "    l_knee: 0.50", "    l_kneee: 0.50");
  expect_error("tigerbot.yaml", "poses.standing.l_kneee", "unknown joint");
}

TEST_F(BadDescription, unknown_joint_in_current_channel_map) {
  replace(yaml_, "joint: waist_yaw}", "joint: waist_roll}");
  expect_error("tigerbot.yaml", "current_sense.channels[10].joint", "unknown joint");
}

TEST_F(BadDescription, leg_without_intersecting_hip_axes_is_refused) {
  // Move the hip pitch axis 1 cm down: the hip is no longer spherical, the closed-form IK fails.
  const std::string from =
      "    <parent link=\"l_hip_roll_link\"/>\n    <child link=\"l_thigh\"/>\n"
      "    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>";
  replace(urdf_, from,
          "    <parent link=\"l_hip_roll_link\"/>\n    <child link=\"l_thigh\"/>\n"
          "    <origin xyz=\"0 0 -0.01\" rpy=\"0 0 0\"/>");
  expect_error("tigerbot.urdf", "joint l_hip_roll", "hip axes must meet");
}

TEST_F(BadDescription, link_without_inertial_is_refused) {
  const auto at = urdf_.find("<link name=\"head\">");
  ASSERT_NE(at, std::string::npos);
  const auto s = urdf_.find("<inertial>", at), e = urdf_.find("</inertial>", at);
  urdf_.erase(s, e + std::string("</inertial>").size() - s);
  expect_error("tigerbot.urdf", "link head inertial", "missing");
}

TEST_F(BadDescription, pose_outside_limits_is_refused) {
  replace(yaml_, "    l_knee: 0.50", "    l_knee: 3.0");
  expect_error("tigerbot.yaml", "poses.standing.l_knee", "outside");
}

TEST_F(BadDescription, pose_beyond_the_servos_reach_is_refused_though_within_the_urdf) {
  replace(yaml_, "    l_knee: 0.50", "    l_knee: 2.0");  // URDF to 2.2; the servo to 1.5708
  expect_error("tigerbot.yaml", "poses.standing.l_knee", "servo");
}

TEST_F(BadDescription, unknown_keys_are_refused_naming_the_field) {
  replace(yaml_, "imu_link: imu", "imu_link: imu\nimu_lnk: imu");
  expect_error("tigerbot.yaml", "imu_lnk", "unknown");
}

TEST_F(BadDescription, unknown_key_in_a_joint_or_section_is_refused) {
  replace(yaml_, "sign: -1, offset_rad: 0.0}", "sign: -1, ofset_rad: 0.3}");
  expect_error("tigerbot.yaml", "joints.r_hip_pitch.ofset_rad", "unknown");
}

TEST_F(BadDescription, unknown_key_in_the_current_sense_block_is_refused) {
  replace(yaml_, "  adc_bits: 10", "  adc_bit: 12\n  adc_bits: 10");
  expect_error("tigerbot.yaml", "current_sense.adc_bit", "unknown");
}

TEST_F(BadDescription, current_sense_ranges_are_the_estimators) {
  replace(yaml_, "  adc_bits: 10", "  adc_bits: 4");  // the estimator refused it; now all do
  expect_error("tigerbot.yaml", "current_sense.adc_bits", "");
}

TEST_F(BadDescription, a_servo_channel_used_twice_is_refused) {
  replace(yaml_, "servo_channel: 24, pulse_us", "servo_channel: 16, pulse_us");  // l_hip_yaw's
  expect_error("tigerbot.yaml", "held_servos[0].servo_channel", "used twice");
}

TEST_F(BadDescription, current_channels_out_of_order_are_refused) {
  replace(yaml_, "{channel: 10, joint: waist_yaw}", "{channel: 12, joint: waist_yaw}");
  expect_error("tigerbot.yaml", "current_sense.channels[10].channel", "in order");
}

TEST(RobotModelLoad, joint_limits_are_the_urdfs_within_the_servos_reach) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  const Joint& knee = m.joints[static_cast<size_t>(m.joint_index("l_knee"))];
  EXPECT_DOUBLE_EQ(knee.urdf_lower_rad, -0.1);
  EXPECT_DOUBLE_EQ(knee.urdf_upper_rad, 2.2);
  EXPECT_DOUBLE_EQ(knee.lower_rad, -0.1);
  // 2500 us at 636.62 us/rad from the 1500 us neutral: the servo's half travel.
  EXPECT_NEAR(knee.upper_rad, 1000.0 / 636.62, 1e-12);
  const Joint& rknee = m.joints[static_cast<size_t>(m.joint_index("r_knee"))];  // sign -1
  EXPECT_NEAR(rknee.upper_rad, 1000.0 / 636.62, 1e-12);
  // A joint the servo covers keeps the URDF's limits.
  const Joint& yaw = m.joints[static_cast<size_t>(m.joint_index("l_hip_yaw"))];
  EXPECT_DOUBLE_EQ(yaw.lower_rad, -0.785);
  EXPECT_DOUBLE_EQ(yaw.upper_rad, 0.785);
  // Every joint's limits map inside the pulse range, without a clamp.
  for (int j = 0; j < m.nq(); ++j) {
    const ServoPulseMap map = m.servo_map(j);
    for (double q : {m.joints[static_cast<size_t>(j)].lower_rad,
                     m.joints[static_cast<size_t>(j)].upper_rad}) {
      EXPECT_FALSE(servo_pulse_us(map, q, 0).clamped) << m.joints[static_cast<size_t>(j)].name;
    }
  }
  ASSERT_EQ(m.held_servos.size(), 10u);
  EXPECT_EQ(m.held_servos[0].servo_channel, 24);
  EXPECT_EQ(m.held_servos[0].pulse_us, 1500);
}

TEST(RobotModelLoad, leg_joints_are_in_the_one_leg_ordering) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  for (int s : {kLeft, kRight}) {
    for (int k = 0; k < kLegJoints; ++k) {
      const Joint& J = m.joints[static_cast<size_t>(m.legs[static_cast<size_t>(s)].q[k])];
      EXPECT_EQ(J.name, std::string(s == kLeft ? "l_" : "r_") + leg_joint_name(k));
      EXPECT_EQ(J.leg, s);
      EXPECT_EQ(J.leg_joint, k);
    }
  }
  EXPECT_EQ(m.joints[static_cast<size_t>(m.joint_index("waist_yaw"))].leg_joint, -1);
}

}  // namespace
}  // namespace poise::model
