#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "policy_fixture.hpp"
#include "rt/config_error.hpp"

namespace poise::policy {
namespace {

std::string write_config(const std::string& body) {
  static int n = 0;
  const auto dir = std::filesystem::path(POISE_SOURCE_DIR) / "config" / "policy";
  const auto p =
      std::filesystem::temp_directory_path() /
      ("poise_policy_cfg_" + std::to_string(::getpid()) + "_" + std::to_string(n++) + ".yaml");
  std::ofstream(p) << "robot: " << (dir / "../robots/tigerbot/tigerbot.yaml").string() << "\n"
                   << "pose_table: " << (dir / "pose_table.yaml").string() << "\n"
                   << body;
  return p.string();
}

std::string error_of(const std::string& body) {
  const std::string p = write_config(body);
  try {
    load_policy_config(p);
  } catch (const ConfigError& e) {
    std::filesystem::remove(p);
    return e.field() + ": " + e.reason();
  }
  std::filesystem::remove(p);
  return "";
}

TEST(PolicyConfig, shipped_settings_carry_the_thesis_thresholds) {
  const auto& c = test::setup().cfg;
  EXPECT_EQ(c.thesis.forward_counts, 350);
  EXPECT_EQ(c.thesis.backward_counts, 1000);
  EXPECT_EQ(c.limits.servo_speed_radps, 9.5);
  EXPECT_EQ(c.controller, "poise");
  EXPECT_EQ(test::setup().joints.nq, 13);
  // Shipped without the preload (it costs the estimator), and none when the section is absent;
  // the step answers' 1.6 deadbands (2 us at 636.62 us/rad) read as given.
  EXPECT_EQ(c.stance.sway_preload_rad, 0.0);
  const std::string p = write_config("");
  EXPECT_EQ(load_policy_config(p).stance.sway_preload_rad, 0.0);
  std::filesystem::remove(p);
  const std::string q = write_config("stance: {sway_preload_rad: 0.005}\n");
  EXPECT_EQ(load_policy_config(q).stance.sway_preload_rad, 0.005);
  std::filesystem::remove(q);
}

TEST(PolicyConfig, thresholds_are_configurable) {
  const std::string p = write_config("thesis: {forward_counts: 400, backward_counts: 900}\n");
  const PolicyConfig c = load_policy_config(p);
  std::filesystem::remove(p);
  EXPECT_EQ(c.thesis.forward_counts, 400);
  EXPECT_EQ(c.thesis.backward_counts, 900);
}

TEST(PolicyConfig, unknown_fields_and_out_of_range_values_name_the_field) {
  EXPECT_NE(error_of("damped: {omega_in: 3}\n").find("damped.omega_in: unknown field"),
            std::string::npos);
  EXPECT_NE(error_of("limits: {servo_speed_radps: -1}\n").find("limits.servo_speed_radps"),
            std::string::npos);
  EXPECT_NE(error_of("return: {approach_side: 0.5}\n").find("return.approach_side"),
            std::string::npos);
  EXPECT_NE(error_of("bogus: 1\n").find("bogus: unknown field"), std::string::npos);
  EXPECT_NE(error_of("step: {answer_side_pitch_share: -0.1}\n").find("step.answer_side_pitch_share"),
            std::string::npos);
  EXPECT_NE(error_of("stance: {sway_preload_rad: -0.001}\n").find("stance.sway_preload_rad"),
            std::string::npos);
  EXPECT_NE(error_of("stance: {preload: 0.01}\n").find("stance.preload: unknown field"),
            std::string::npos);
  EXPECT_NE(error_of("thesis: {a: x}\n").find("thesis.a: not a number"), std::string::npos);
  EXPECT_EQ(error_of(""), "");
}

TEST(PolicyConfig, missing_file_is_a_config_error) {
  EXPECT_THROW(load_policy_config("/nonexistent/poise.yaml"), ConfigError);
}

TEST(PolicyConfig, unknown_controller_name_is_a_config_error) {
  const auto& s = test::setup();
  EXPECT_THROW(make_controller("lqr", s.joints, s.table, s.cfg), ConfigError);
  for (const auto& n : controller_names())
    EXPECT_NE(make_controller(n, s.joints, s.table, s.cfg, &*s.robot), nullptr);
  EXPECT_THROW(make_controller("imu_step", s.joints, s.table, s.cfg), ConfigError);
}

}  // namespace
}  // namespace poise::policy
