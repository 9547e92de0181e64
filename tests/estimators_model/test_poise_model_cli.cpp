// poise-model as scripts use it: the summary fields on good input; exit code 2 with the file,
// the element and the reason on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tigerbot_paths.hpp"

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string err;
};

CliRun run(const std::string& args) {
  // One file per test: ctest -j runs these tests in parallel processes.
  const fs::path err_file =
      fs::temp_directory_path() /
      ("poise_model_cli_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".err");
  const std::string cmd =
      std::string(POISE_MODEL_EXE) + " " + args + " 2>" + err_file.string() + " >/dev/null";
  const int st = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(PoiseModelCli, writes_every_summary_field) {
  const fs::path out = fs::temp_directory_path() / "poise_model_cli.json";
  const CliRun r = run("--config " + poise::model::test::tigerbot_yaml() + " --json " +
                       out.string() + " --ik-poses 2000 --mujoco-poses 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out.string()));
  EXPECT_NEAR(j["mass_kg"].get<double>(), 4.31, 1e-12);
  EXPECT_NEAR(j["height_m"].get<double>(), 0.787, 1e-12);
  ASSERT_EQ(j["joints"].size(), 13u);
  EXPECT_EQ(j["joints"][3]["name"], "l_knee");
  EXPECT_TRUE(j["joints"][3].contains("lower_rad"));
  EXPECT_TRUE(j["joints"][3].contains("upper_rad"));
  EXPECT_LT(j["ik_roundtrip_max_err_rad"].get<double>(), 1e-9);
#ifdef POISE_MODEL_WITH_MUJOCO
  EXPECT_LT(j["fk_vs_mujoco_max_err_m"].get<double>(), 1e-12);
  EXPECT_LT(j["gravity_vs_mujoco_max_err_Nm"].get<double>(), 1e-9);
#endif
  for (const char* k : {"fk", "ik", "gravity"}) {
    EXPECT_GT(j["median_ns_per_call"][k].get<double>(), 0.0) << k;
  }
  fs::remove(out);
}

TEST(PoiseModelCli, missing_config_exits_2_naming_the_file) {
  const CliRun r = run("--config /nonexistent/robot.yaml --json -");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/robot.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
}

TEST(PoiseModelCli, unknown_joint_exits_2_naming_file_element_reason) {
  const fs::path dir = fs::temp_directory_path() / "poise_model_cli_bad";
  fs::create_directories(dir);
  std::string y = slurp(poise::model::test::tigerbot_yaml());
  y.replace(y.find("name: l_ankle_roll,"), 19, "name: l_ankle_rool,");
  std::ofstream(dir / "robot.yaml") << y;
  fs::copy_file(poise::model::test::tigerbot_dir() + "/tigerbot.urdf", dir / "tigerbot.urdf",
                fs::copy_options::overwrite_existing);
  const CliRun r = run("--config " + (dir / "robot.yaml").string() + " --json -");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robot.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joints.l_ankle_rool"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown joint"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(PoiseModelCli, malformed_urdf_exits_2_naming_the_urdf) {
  const fs::path dir = fs::temp_directory_path() / "poise_model_cli_bad_urdf";
  fs::create_directories(dir);
  fs::copy_file(poise::model::test::tigerbot_yaml(), dir / "tigerbot.yaml",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "tigerbot.urdf") << "<robot name=\"x\"><link name=\"a\"></robot";
  const CliRun r = run("--config " + (dir / "tigerbot.yaml").string() + " --json -");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("tigerbot.urdf"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(PoiseModelCli, missing_json_flag_exits_2) {
  const CliRun r = run("--config " + poise::model::test::tigerbot_yaml());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;
}

}  // namespace
