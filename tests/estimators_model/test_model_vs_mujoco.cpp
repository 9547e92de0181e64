// The robot model against MuJoCo 2.2.2 on the same URDF: body poses to 1e-12 m, gravity torques
// to 1e-9 N·m in single and double support, and the check itself fails on a wrong model.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <random>

#include "estimators/model/mjcf_export.hpp"
#include "estimators/model/robot_model.hpp"
#include "tigerbot_paths.hpp"
#include "tools/model/model_checks.hpp"
#include "tools/model/mujoco_checks.hpp"

namespace poise::model {
namespace {

TEST(ModelVsMujoco, fk_equals_mujoco_body_poses_within_1e_12) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  const FkVsMujoco r = fk_vs_mujoco(m, 500, 11);
  EXPECT_EQ(r.bodies_compared, 500 * static_cast<int>(m.links.size()));
  EXPECT_LE(r.max_pos_err_m, 1e-12);
  EXPECT_LE(r.max_rot_err, 1e-12);
}

TEST(ModelVsMujoco, gravity_equals_mujoco_inverse_dynamics_at_rest_within_1e_9) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  const GravityVsMujoco r = gravity_vs_mujoco(m, 300, 12);
  EXPECT_EQ(r.poses, 300);
  EXPECT_GT(r.max_abs_tau_Nm, 1.0);  // the torques compared are not trivially small
  EXPECT_LE(r.max_err_single_Nm, 1e-9);
  EXPECT_LE(r.max_err_double_Nm, 1e-9);
}

TEST(ModelVsMujoco, inertial_torque_equals_mujoco_inverse_dynamics_along_a_trajectory) {
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  const InertialVsMujoco r = inertial_vs_mujoco(m, 100, 13);
  EXPECT_EQ(r.samples, 200);
  std::printf("inertial torque vs MuJoCo: max error %.3g N·m of %.3g N·m\n", r.max_err_Nm,
              r.max_abs_tau_Nm);
  EXPECT_GT(r.max_abs_tau_Nm, 0.1);  // the torques compared are not trivially small
  EXPECT_LE(r.max_err_Nm, 2e-3 * r.max_abs_tau_Nm);
}

TEST(ModelVsMujoco, fk_check_detects_a_1mm_longer_thigh) {
  RobotModel m = load_robot_model(test::tigerbot_yaml());
  EXPECT_LE(fk_vs_mujoco(m, 10, 1).max_pos_err_m, 1e-12);
  // A thigh 1 mm longer in the model than in the URDF MuJoCo loads: the check must see it.
  const int knee_link = m.joints[static_cast<size_t>(m.joint_index("l_knee"))].link;
  m.links[static_cast<size_t>(knee_link)].X_parent_joint.p.z() -= 1e-3;
  EXPECT_GT(fk_vs_mujoco(m, 10, 1).max_pos_err_m, 1e-4);
}

TEST(ModelVsMujoco, exported_mjcf_has_the_mass_distribution_of_mujocos_own_urdf_load) {
  // The gravity check runs MuJoCo on the MJCF exported from the model; this ties that MJCF back
  // to the URDF as MuJoCo's own parser reads it: same total mass, same COM at random poses.
  const RobotModel m = load_robot_model(test::tigerbot_yaml());
  std::array<char, 1000> err{};
  mjModel* direct = mj_loadXML(m.urdf_path.c_str(), nullptr, err.data(), 1000);
  ASSERT_NE(direct, nullptr) << err.data();
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / "poise_pelvis.xml";
  std::ofstream(tmp) << to_mjcf(m, 0);
  mjModel* exported = mj_loadXML(tmp.c_str(), nullptr, err.data(), 1000);
  ASSERT_NE(exported, nullptr) << err.data();
  std::filesystem::remove(tmp);
  EXPECT_NEAR(mj_getTotalmass(direct), mj_getTotalmass(exported), 1e-12);
  mjData* dd = mj_makeData(direct);
  mjData* de = mj_makeData(exported);
  std::mt19937_64 rng(4);
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    const auto q = random_pose(m, rng, 0.0, 0.0);
    for (size_t j = 0; j < q.size(); ++j) {
      const char* name = m.joints[j].name.c_str();
      dd->qpos[direct->jnt_qposadr[mj_name2id(direct, mjOBJ_JOINT, name)]] = q[j];
      de->qpos[exported->jnt_qposadr[mj_name2id(exported, mjOBJ_JOINT, name)]] = q[j];
    }
    mj_kinematics(direct, dd);
    mj_comPos(direct, dd);
    mj_kinematics(exported, de);
    mj_comPos(exported, de);
    // subtree_com of the root body (index 1): the whole robot's COM.
    for (int a = 0; a < 3; ++a)
      worst = std::max(worst, std::abs(dd->subtree_com[3 + a] - de->subtree_com[3 + a]));
  }
  EXPECT_LT(worst, 1e-12);
  mj_deleteData(dd);
  mj_deleteData(de);
  mj_deleteModel(direct);
  mj_deleteModel(exported);
}

}  // namespace
}  // namespace poise::model
