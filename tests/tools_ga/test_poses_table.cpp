// `poise-ga poses` writes the policy's own pose table format: the table it writes loads through
// the policy's loader (load_policy_setup, as poised does from config/policy/poise.yaml) and
// gives the poses the optimiser found, mirrored where the loader mirrors, and the base table's
// entries elsewhere.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <nlohmann/json.hpp>

#include "estimators/model/robot_model.hpp"
#include "policy/balance/make_controller.hpp"
#include "rt/config_error.hpp"
#include "tools/ga/policy_table_entry.hpp"
#include "tools/ga/poses_command.hpp"
#include "tools/ga/poses_config.hpp"

namespace poise::ga {
namespace {

const std::string kSource = POISE_SOURCE_DIR;
const std::string kConfig = kSource + "/tools/ga/poses.yaml";

// A copy of the shipped policy config whose pose_table is `table`.
std::string policy_config_for(const std::string& table, const std::string& dir) {
  YAML::Node root = YAML::LoadFile(kSource + "/config/policy/poise.yaml");
  root["robot"] = kSource + "/config/robots/tigerbot/tigerbot.yaml";
  root["pose_table"] = table;
  const std::string path = dir + "/poise.yaml";
  std::ofstream(path) << YAML::Dump(root) << '\n';
  return path;
}

TEST(PosesTable, a_table_written_by_poses_loads_through_the_policy_with_the_optimised_poses) {
  const std::string dir = testing::TempDir() + "/poses_table_test_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/poses.yaml";
  std::filesystem::remove(out);
  std::filesystem::remove(out + ".run.json");
  // A one-sided sagittal entry (mirrored to the right thigh) and a coronal one (mirrored to the
  // push from the right), one generation each.
  const PosesOptions o = parse_poses_options(
      {"--config", kConfig, "--out", out, "--cells", "thigh_front_medium,side_knee_from_left_hard",
       "--evals", "50", "--settle-s", "0.5", "--threads", "2", "--no-progress"});
  int argc = 0;
  char** argv = nullptr;
  const MpiSession mpi(&argc, &argv);
  ASSERT_EQ(run_poses(o, mpi), 0);

  const policy::PolicySetup setup = policy::load_policy_setup(policy_config_for(out, dir));
  const PosesConfig cfg = load_poses_config(kConfig);
  const policy::PolicyJoints& pj = setup.joints;
  nlohmann::json record;
  std::ifstream(out + ".run.json") >> record;
  ASSERT_EQ(record["cells"].size(), 2U);

  std::set<std::string> optimised;
  for (const nlohmann::json& c : record["cells"]) {
    const TableEntry e{c["entry"]["group"], c["entry"]["direction"], c["entry"]["magnitude"]};
    optimised.insert(e.name());
    policy::JointVec want{};
    for (const PoseJoint& j : cfg.joints) {
      const auto i = static_cast<std::size_t>(pj.index(j.name));
      want[i] = c["q_rad"][j.name].get<double>() - pj.standing_rad[i];
    }
    const policy::JointVec& got = table_entry(setup.table, e);
    const policy::JointVec twin =
        e.group == "thigh"
            ? setup.table.sagittal(policy::SagittalGroup::kThighRight, policy::SagittalDir::kFront,
                                   policy::MagnitudeBin::kMedium)
            : setup.table.coronal(policy::CoronalGroup::kKnee, policy::CoronalSide::kFromRight,
                                  policy::MagnitudeBin::kHard);
    const policy::JointVec want_twin = policy::mirrored(pj, want);
    for (int i = 0; i < pj.nq; ++i) {
      const auto u = static_cast<std::size_t>(i);
      // The policy's writer keeps 6 significant digits.
      EXPECT_NEAR(got[u], want[u], 5e-6) << e.name() << " " << pj.names[u];
      EXPECT_NEAR(twin[u], want_twin[u], 5e-6) << e.name() << " mirrored " << pj.names[u];
    }
  }
  EXPECT_EQ(optimised, (std::set<std::string>{"thigh_front_medium", "side_knee_from_left_hard"}));

  // Every other entry is the base table's.
  for (const TableEntry& e : all_table_entries()) {
    if (optimised.count(e.name())) continue;
    const policy::JointVec& got = table_entry(setup.table, e);
    const policy::JointVec& base = table_entry(cfg.base_table, e);
    for (int i = 0; i < pj.nq; ++i) {
      EXPECT_NEAR(got[static_cast<std::size_t>(i)], base[static_cast<std::size_t>(i)], 5e-6)
          << e.name() << " " << pj.names[static_cast<std::size_t>(i)];
    }
  }
}

TEST(PosesConfig, a_cell_whose_push_is_not_its_entry_is_a_config_error) {
  const PosesConfig cfg = load_poses_config(kConfig);
  const auto check = [&](const TableEntry& e, const std::string& push) {
    check_table_entry(e, sim::parse_push_spec(push), cfg.sim, cfg.base_table, "f", "cells[0]");
  };
  EXPECT_NO_THROW(check({"chest", "front", "hard"}, "R1:8Nm@0.2"));
  EXPECT_NO_THROW(check({"shin", "behind", "soft"}, "R7:0.5Nm@0.2,from=back"));
  EXPECT_THROW(check({"chest", "front", "hard"}, "R2:8Nm@0.2"), ConfigError);            // region
  EXPECT_THROW(check({"chest", "front", "hard"}, "R1:8Nm@0.2,from=back"), ConfigError);  // dir
  EXPECT_THROW(check({"chest", "front", "soft"}, "R1:1.2Nm@0.2"), ConfigError);  // medium bin
  EXPECT_THROW(check({"side_knee", "from_right", "soft"}, "R10:0.4Nm@0.2,from=right"),
               ConfigError);  // the table writes coronal entries from the left
  EXPECT_THROW(check({"elbow", "front", "soft"}, "R1:0.4Nm@0.2"), ConfigError);
  EXPECT_THROW(check({"chest", "front", "soft"}, "R1:10N@0.2"), ConfigError);  // no N·m to bin
}

// A copy of the shipped poses.yaml with mirror_legs on and only the listed joints.
std::string mirrored_config(const std::vector<std::string>& joints, const std::string& dir) {
  YAML::Node root = YAML::LoadFile(kConfig);
  root["sim"] = kSource + "/config/sim/tigerbot_sim.yaml";
  root["base_table"] = kSource + "/config/policy/pose_table.yaml";
  root["mirror_legs"] = true;
  YAML::Node all = root["joints"];
  YAML::Node some;
  for (const std::string& j : joints) some[j] = all[j];
  root["joints"] = some;
  const std::string path = dir + "/poses_mirrored.yaml";
  std::ofstream(path) << YAML::Dump(root) << '\n';
  return path;
}

TEST(PosesConfig, mirror_legs_moves_the_right_leg_as_the_left_mirrored_in_the_sim_and_the_table) {
  const std::string dir = ::testing::TempDir() + "/poses_mirror_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const PosesConfig cfg =
      load_poses_config(mirrored_config({"l_hip_roll", "l_hip_pitch", "l_knee"}, dir));
  ASSERT_EQ(cfg.joints.size(), 3u);
  const auto& robot = cfg.sim.robot;
  const std::vector<double>& q0 = robot.standing_q_rad;
  const std::vector<double> x = {
      0.1, q0[static_cast<std::size_t>(robot.joint_index("l_hip_pitch"))] - 0.2,
      q0[static_cast<std::size_t>(robot.joint_index("l_knee"))] + 0.3};
  std::vector<double> q(q0.size());
  pose_target(cfg.joints, x, q0, q);
  const auto at = [&](const char* name) {
    const auto i = static_cast<std::size_t>(robot.joint_index(name));
    return q[i] - q0[i];
  };
  EXPECT_NEAR(at("l_hip_roll"), 0.1, 1e-12);
  EXPECT_NEAR(at("r_hip_roll"), -0.1, 1e-12);  // roll mirrors with the opposite sign
  EXPECT_NEAR(at("l_hip_pitch"), -0.2, 1e-12);
  EXPECT_NEAR(at("r_hip_pitch"), -0.2, 1e-12);
  EXPECT_NEAR(at("r_knee"), 0.3, 1e-12);
  EXPECT_NEAR(at("r_ankle_pitch"), 0.0, 1e-12);  // not optimised: standing
  // The table gets the same pose for both legs.
  policy::PoseTable table = cfg.base_table;
  set_table_entry(table, cfg.policy_joints, {"chest", "front", "hard"}, cfg.joints, x);
  const policy::JointVec& dq = table_entry(table, {"chest", "front", "hard"});
  const auto pi = [&](const char* name) {
    return static_cast<std::size_t>(cfg.policy_joints.index(name));
  };
  EXPECT_NEAR(dq[pi("r_hip_roll")], -0.1, 1e-12);
  EXPECT_NEAR(dq[pi("r_hip_pitch")], -0.2, 1e-12);
  EXPECT_NEAR(dq[pi("r_knee")], 0.3, 1e-12);
}

TEST(PosesConfig, an_unknown_key_is_a_config_error_naming_it) {
  const std::string dir = ::testing::TempDir() + "/poses_unknown_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  for (const char* key : {"mirror_leg", "timeline.react", "score.window"}) {
    YAML::Node root = YAML::LoadFile(kConfig);
    root["sim"] = kSource + "/config/sim/tigerbot_sim.yaml";
    root["base_table"] = kSource + "/config/policy/pose_table.yaml";
    const std::string k = key;
    const auto dot = k.find('.');
    if (dot == std::string::npos)
      root[k] = true;
    else
      root[k.substr(0, dot)][k.substr(dot + 1)] = 0.1;
    const std::string path = dir + "/poses.yaml";
    std::ofstream(path) << YAML::Dump(root) << '\n';
    try {
      load_poses_config(path);
      ADD_FAILURE() << key << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(k.substr(dot == std::string::npos ? 0 : dot + 1)),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(PosesConfig, mirror_legs_takes_left_leg_joints_only) {
  const std::string dir = ::testing::TempDir() + "/poses_mirror_bad_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  EXPECT_THROW(load_poses_config(mirrored_config({"l_knee", "r_knee"}, dir)), ConfigError);
  EXPECT_THROW(load_poses_config(mirrored_config({"r_hip_pitch"}, dir)), ConfigError);
}

}  // namespace
}  // namespace poise::ga
