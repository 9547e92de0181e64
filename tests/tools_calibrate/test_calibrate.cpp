// poise-calibrate: its fits on known data, the calibration file's reader, and the whole
// procedure on a simulated robot built differently from its description (the sim YAML's
// as_built: per-channel K and offsets, the IMU board's mounting, a reversed servo).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "estimators/model/robot_model.hpp"
#include "rt/config_error.hpp"
#include "tools/calibrate/calibration_fit.hpp"

namespace poise::calib {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = POISE_SOURCE_DIR;
const std::string kRobotYaml = kSrc + "/config/robots/tigerbot/tigerbot.yaml";

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("poise_calibrate_" + name + "_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

struct ToolRun {
  int exit_code = -1;
  std::string err;
};

ToolRun run_tool(const std::string& args, const fs::path& dir) {
  const std::string err = (dir / "stderr.txt").string();
  const std::string cmd = std::string(POISE_CALIBRATE_BIN) + " " + args + " >" +
                          (dir / "stdout.txt").string() + " 2>" + err;
  const int st = std::system(cmd.c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(err)};
}

// The shipped sim YAML with its robot path made absolute, a short settle (the procedure lifts
// the robot into a stand at once) and the given as_built section.
fs::path perturbed_sim(const fs::path& dir, const std::string& as_built) {
  std::string y = slurp(kSrc + "/config/sim/tigerbot_sim.yaml");
  y = std::regex_replace(y, std::regex("robot: \\.\\./robots/tigerbot/tigerbot.yaml"), "robot: " + kRobotYaml);
  y = std::regex_replace(y, std::regex("settle_s: 12.0"), "settle_s: 0.5");
  y += "\nas_built:\n" + as_built;
  const fs::path p = dir / "sim.yaml";
  std::ofstream(p) << y;
  return p;
}

TEST(CalibrationFit, a_line_through_noisy_points_has_its_slope_and_a_standard_error_that_covers_it) {
  std::vector<double> x, y;
  uint64_t s = 7;
  for (int i = 0; i < 40; ++i) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double noise = (static_cast<double>(s >> 11) / 9007199254740992.0 - 0.5) * 0.01;
    x.push_back(0.02 * i);
    y.push_back(0.004 + 1.45 * x.back() + noise);
  }
  const LineFit f = fit_line(x, y);
  EXPECT_NEAR(f.b, 1.45, 4 * f.se_b);
  EXPECT_GT(f.se_b, 0.0);
  EXPECT_NEAR(f.a, 0.004, 0.005);
  EXPECT_GT(f.r_squared, 0.99);
  EXPECT_NEAR(f.x_span, 0.78, 1e-12);
}

TEST(CalibrationFit, the_mounting_is_recovered_through_an_accelerometer_bias) {
  const Eigen::Matrix3d R_IS = model::rotation_from_rpy({0.1, -0.2, 0.3});
  const Eigen::Vector3d bias(0.2, -0.15, 0.1);
  std::vector<Eigen::Vector3d> u = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, f;
  for (const auto& uk : u) f.push_back(9.81 * R_IS.transpose() * uk + bias);
  const MountFit m = fit_mount(u, f);
  ASSERT_TRUE(m.ok);
  EXPECT_LT(rotation_angle_rad(m.R_IS * R_IS.transpose()), 1e-9);
  EXPECT_LT((m.bias_mps2 - bias).norm(), 1e-9);
  EXPECT_NEAR(m.g_mps2, 9.81, 1e-9);
  // One tilted pose and upright only: a bias and a rotation cannot be told apart.
  EXPECT_FALSE(fit_mount({u[0], u[1]}, {f[0], f[1]}).ok);
}

TEST(CalibrationFile, the_robot_model_reads_it_and_refuses_unknown_keys_and_another_robot) {
  const fs::path d = temp_dir("file");
  const fs::path cal = d / "cal.yaml";
  std::ofstream(cal) << "robot: tigerbot\n"
                        "current_channels:\n"
                        "  - {channel: 2, joint: l_knee, offset_counts: 3.5, noise_counts: 0.4,\n"
                        "     torque_constant_Nm_per_A: 0.6, idle_A: 0.01}\n"
                        "imu: {mount_rpy_rad: [0.1, 0, 0]}\n";
  model::RobotModel m = model::load_robot_model(kRobotYaml);
  model::apply_calibration_file(m, cal.string());
  EXPECT_DOUBLE_EQ(m.current_channels[2].offset_counts, 3.5);
  EXPECT_DOUBLE_EQ(m.current_channels[2].torque_constant_Nm_per_A, 0.6);
  EXPECT_TRUE(m.current_channels[2].torque_fitted);
  EXPECT_DOUBLE_EQ(m.current_channels[3].torque_constant_Nm_per_A, 0.69);  // nominal kept
  EXPECT_NEAR(m.R_IS(2, 1), std::sin(0.1), 1e-12);

  // Named by the robot YAML: load_robot_model applies it.
  std::string y = slurp(kRobotYaml);
  y = std::regex_replace(y, std::regex("urdf: tigerbot.urdf"), "urdf: " + kSrc + "/config/robots/tigerbot/tigerbot.urdf");
  std::ofstream(d / "robot.yaml") << y << "calibration: cal.yaml\n";
  EXPECT_DOUBLE_EQ(model::load_robot_model((d / "robot.yaml").string()).current_channels[2].idle_A, 0.01);

  const auto refused = [&](const std::string& text, const std::string& field) {
    std::ofstream(cal) << text;
    model::RobotModel mm = model::load_robot_model(kRobotYaml);
    try {
      model::apply_calibration_file(mm, cal.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), cal.string());
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused("robot: tigerbot\nimu: {mount_rpy_rad: [0, 0, 0], mount: 1}\n", "imu.mount");
  refused("robot: otherbot\n", "robot");
  refused("robot: tigerbot\ncurrent_channels: [{channel: 2, joint: r_knee, offset_counts: 1}]\n",
          "current_channels[0].joint");
  refused("robot: tigerbot\ncurrent_channels: [{channel: 2, joint: l_knee, ofset_counts: 1}]\n",
          "ofset_counts");
}

// The as-built robot: channels 2 (LK), 3 (LH), 7 (RK), 9 (RLR) with other K, idle and offsets
// than described, channel 0 (LAL) and 4 (LLR) offset only, and the IMU board turned by
// (8, -6, 15) degrees.
constexpr const char* kAsBuilt =
    "  imu_mount_rpy_rad: [0.14, -0.10, 0.26]\n"
    "  current_channels:\n"
    "    - {channel: 0, offset_V: 0.030}\n"
    "    - {channel: 2, offset_V: 0.020, torque_constant_Nm_per_A: 0.62, idle_A: 0.012}\n"
    "    - {channel: 3, offset_V: 0.045, torque_constant_Nm_per_A: 0.78}\n"
    "    - {channel: 4, offset_V: 0.015}\n"
    "    - {channel: 7, offset_V: 0.010, torque_constant_Nm_per_A: 0.74, idle_A: 0.002}\n"
    "    - {channel: 9, offset_V: 0.025, torque_constant_Nm_per_A: 0.65}\n";

void expect_recovery(const std::string& name, const std::string& extra_flags) {
  const fs::path d = temp_dir(name);
  const fs::path sim = perturbed_sim(d, kAsBuilt);
  const fs::path out = d / "cal.yaml", report = d / "report.json";
  const ToolRun r = run_tool("--config " + kSrc + "/config/tigerbot.yaml --driver sim --sim-config " +
                             sim.string() + " --out " + out.string() + " --report " + report.string() +
                             extra_flags,
                         d);
  ASSERT_EQ(r.exit_code, 0) << r.err << slurp((d / "stdout.txt").string());
  model::RobotModel m = model::load_robot_model(kRobotYaml);
  model::apply_calibration_file(m, out.string());

  const double counts_per_V = 1024.0 / 5.0;
  const std::array<double, 11> offset_V = {0.030, 0, 0.020, 0.045, 0.015, 0, 0, 0.010, 0, 0.025, 0};
  for (int c = 0; c < 11; ++c) {
    const model::CurrentChannel& cc = m.current_channels[static_cast<size_t>(c)];
    ASSERT_TRUE(cc.offset_measured) << c;
    const double truth = offset_V[static_cast<size_t>(c)] * counts_per_V;
    if (truth > 0) {
      EXPECT_NEAR(cc.offset_counts, truth, 0.05 * truth) << "channel " << c;
    } else {
      // No offset: the channel's zero sits at the ADC's bottom, where a count is 0..1.
      EXPECT_LT(cc.offset_counts, 1.0) << "channel " << c;
    }
  }
  const std::array<std::pair<int, double>, 4> K = {{{2, 0.62}, {3, 0.78}, {7, 0.74}, {9, 0.65}}};
  for (const auto& [c, k] : K) {
    const model::CurrentChannel& cc = m.current_channels[static_cast<size_t>(c)];
    ASSERT_TRUE(cc.torque_fitted) << c;
    EXPECT_NEAR(cc.torque_constant_Nm_per_A, k, 0.05 * k) << "channel " << c;
  }
  // Channels built as described come out near the nominal K (0.69).
  for (int c : {1, 5, 6, 8}) {
    if (m.current_channels[static_cast<size_t>(c)].torque_fitted) {
      EXPECT_NEAR(m.current_channels[static_cast<size_t>(c)].torque_constant_Nm_per_A, 0.69, 0.05 * 0.69) << c;
    }
  }
  EXPECT_NEAR(m.current_channels[2].idle_A, 0.012, 0.003);  // 0.4 mA measured angles, 2 mA commanded
  const Eigen::Matrix3d truth = model::rotation_from_rpy({0.14, -0.10, 0.26});
  const double err = rotation_angle_rad(m.R_IS * truth.transpose());
  EXPECT_LT(err, 0.05 * rotation_angle_rad(truth)) << "mounting error " << err << " rad";
  // The waist's yaw is never loaded by gravity: not fitted, and said so.
  EXPECT_FALSE(m.current_channels[10].torque_fitted);
  const nlohmann::json j = nlohmann::json::parse(slurp(report.string()));
  EXPECT_TRUE(j.at("trusted").get<bool>());
  EXPECT_NE(j.at("current_channels")[10].at("not_fitted").get<std::string>().find("WY"), std::string::npos);
}

TEST(PoiseCalibrate, recovers_the_simulated_robots_K_offsets_and_imu_mounting_within_5_percent) {
  expect_recovery("recover", "");
}

// As on the SSC-32, which reports no joint angles: the legs stand where the servos' stiffness
// lets gravity put them, and the procedure fits that sag (the sim's servo: 0.1 rad of error for
// full torque, 3.43 N·m, about 0.03 rad/N·m).
TEST(PoiseCalibrate, recovers_them_within_5_percent_from_commanded_angles_fitting_the_servos_sag) {
  expect_recovery("recover_cmd", " --no-joint-angles");
}

TEST(PoiseCalibrate, refuses_a_reversed_servo_and_a_channel_below_the_adc_naming_them) {
  const fs::path d = temp_dir("refuse");
  const fs::path sim = perturbed_sim(d,
                                     "  reversed_servos: [r_knee]\n"
                                     "  current_channels:\n"
                                     "    - {channel: 5, offset_V: -0.05}\n");
  const fs::path out = d / "cal.yaml", report = d / "report.json";
  const ToolRun r = run_tool("--config " + kSrc + "/config/tigerbot.yaml --driver sim --sim-config " +
                             sim.string() + " --out " + out.string() + " --report " + report.string() +
                             " --settle-s 0.4 --measure-s 0.2",
                         d);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("current channel 5 (RAL"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const nlohmann::json j = nlohmann::json::parse(slurp(report.string()));
  bool knee_reversed = false;
  for (const auto& s : j.at("servo_signs")) {
    if (s.at("joint") == "r_knee") knee_reversed = s.at("note").get<std::string>().find("reversed") == 0;
  }
  EXPECT_TRUE(knee_reversed) << j.at("servo_signs").dump();
  // Every other checked joint agrees with its description.
  for (const auto& s : j.at("servo_signs")) {
    if (s.at("joint") != "r_knee" && s.at("checked").get<bool>()) {
      EXPECT_GT(s.at("agreement").get<double>(), 0.5) << s.dump();
    }
  }
}

TEST(PoiseCalibrate, bad_command_lines_exit_2) {
  const fs::path d = temp_dir("cli");
  EXPECT_EQ(run_tool("--config " + kSrc + "/config/tigerbot.yaml --driver sideways --out x", d).exit_code, 2);
  EXPECT_EQ(run_tool("--driver sim --out x", d).exit_code, 2);
  EXPECT_EQ(run_tool("--help", d).exit_code, 0);
}

}  // namespace
}  // namespace poise::calib
