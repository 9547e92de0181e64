// Centre of mass, the split law and gravity torques, checked against independent sums written
// out here (docs/method.md §4's formula over "links above j" by brute force), against static
// equilibrium, and for allocation. The cross-check against MuJoCo is in test_model_vs_mujoco.cpp.
#include <gtest/gtest.h>

#include <random>

#include "estimators/model/gravity.hpp"
#include "estimators/model/inertial_torque.hpp"
#include "estimators/model/kinematics.hpp"
#include "estimators/model/robot_model.hpp"
#include "rt/alloc_counter.hpp"
#include "tigerbot_paths.hpp"
#include "tools/model/model_checks.hpp"

namespace poise::model {
namespace {

class Gravity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new RobotModel(load_robot_model(test::tigerbot_yaml())); }
  static void TearDownTestSuite() { delete model_; }
  static const RobotModel& m() { return *model_; }
  static RobotModel* model_;
};
RobotModel* Gravity::model_ = nullptr;

bool in_subtree(const RobotModel& m, int link, int root) {
  for (int l = link; l >= 0; l = m.links[static_cast<size_t>(l)].parent) {
    if (l == root) return true;
  }
  return false;
}

Eigen::Matrix3d tilt(double roll, double pitch) {
  return (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

TEST_F(Gravity, load_torque_with_the_weights_as_loads_is_gravity_torque) {
  // The inertial torque's moment sums are gravity's with other loads: with F_i = m_i g they
  // must give gravity_torque exactly, in every support mode.
  RobotData d = make_robot_data(m());
  const size_t n = m().links.size();
  std::vector<Eigen::Vector3d> F(n), N(n, Eigen::Vector3d::Zero()), sF(n), sM(n);
  std::vector<double> tau(static_cast<size_t>(m().nq())), tau2(tau.size());
  std::mt19937_64 rng(7);
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    const auto q = random_pose(m(), rng);
    const Eigen::Matrix3d R_WP = tilt(0.2 * (k % 3 - 1), 0.1 * (k % 5 - 2));
    const Eigen::Vector3d g_P = R_WP.transpose() * Eigen::Vector3d(0, 0, -kGravity_m_s2);
    for (Support s : {Support::kLeftFoot, Support::kRightFoot, Support::kDoubleByCom}) {
      gravity_torque(m(), d, q, R_WP, s, tau);
      for (size_t i = 0; i < n; ++i) F[i] = m().links[i].mass_kg * g_P;
      load_torque(m(), d, F, N, sF, sM, tau2);
      for (size_t j = 0; j < tau.size(); ++j) worst = std::max(worst, std::abs(tau[j] - tau2[j]));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST_F(Gravity, inertial_torque_is_zero_at_rest_and_allocates_nothing) {
  RobotData d = make_robot_data(m());
  InertialTorque it;
  it.init(m());
  std::vector<double> tau(static_cast<size_t>(m().nq()), 0.0);
  const std::vector<double>& q = m().standing();
  ASSERT_TRUE(rt::alloc_counting_active());
  rt::AllocScope scope;
  for (int k = 0; k < 10; ++k) {
    gravity_torque(m(), d, q, Eigen::Matrix3d::Identity(), Support::kDoubleByCom, tau);
    for (double& x : tau) x = 0.0;
    it.step(m(), d, 1e-3, tau);
    for (double x : tau) EXPECT_LT(std::abs(x), 1e-9);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST_F(Gravity, com_is_the_mass_weighted_mean_of_link_coms) {
  RobotData d = make_robot_data(m());
  std::mt19937_64 rng(1);
  const auto q = random_pose(m(), rng);
  forward_kinematics(m(), d, q);
  center_of_mass(m(), d);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  for (size_t i = 0; i < m().links.size(); ++i) {
    sum += m().links[i].mass_kg * (d.X_PL[i] * m().links[i].com_L);
    mass += m().links[i].mass_kg;
  }
  EXPECT_LT((d.p_P_com - sum / mass).norm(), 1e-15);
}

TEST_F(Gravity, single_support_equals_spec_sum_over_links_above_each_joint) {
  RobotData d = make_robot_data(m());
  std::vector<double> tau(13);
  std::mt19937_64 rng(2);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const auto q = random_pose(m(), rng);
    const Eigen::Matrix3d R_WP = tilt(0.2 * (k % 3 - 1), 0.1 * (k % 5 - 2));
    const Eigen::Vector3d g_P = R_WP.transpose() * Eigen::Vector3d(0, 0, -kGravity_m_s2);
    for (int foot : {kLeft, kRight}) {
      gravity_torque(m(), d, q, R_WP, foot == kLeft ? Support::kLeftFoot : Support::kRightFoot,
                     tau);
      const int foot_link = m().legs[static_cast<size_t>(foot)].foot;
      for (size_t j = 0; j < 13; ++j) {
        const Joint& J = m().joints[j];
        const Pose& X = d.X_PL[static_cast<size_t>(J.link)];
        const Eigen::Vector3d a = X.R * m().links[static_cast<size_t>(J.link)].axis_J;
        // "Above j" = the links on the side of j away from the stance foot.
        const bool foot_below = in_subtree(m(), foot_link, J.link);
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (size_t i = 0; i < m().links.size(); ++i) {
          const bool child_side = in_subtree(m(), static_cast<int>(i), J.link);
          if (child_side == foot_below) continue;  // same side as the foot: not above
          const Eigen::Vector3d c = d.X_PL[i] * m().links[i].com_L;
          sum += (c - X.p).cross(m().links[i].mass_kg * g_P);
        }
        // Above = the URDF parent side: + sign; above = the child side: the servo holds the
        // child, so the torque on the child is the opposite of gravity's moment.
        const double want = foot_below ? a.dot(sum) : -a.dot(sum);
        worst = std::max(worst, std::abs(tau[j] - want));
      }
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST_F(Gravity, symmetric_standing_splits_evenly_and_knees_carry_the_weight) {
  RobotData d = make_robot_data(m());
  std::vector<double> tau(13);
  gravity_torque(m(), d, m().standing(), Eigen::Matrix3d::Identity(), Support::kDoubleByCom, tau);
  EXPECT_NEAR(d.load_share[kLeft], 0.5, 1e-12);
  EXPECT_FALSE(d.split_clamped);
  const auto at = [&](const char* s) {
    return tau[static_cast<size_t>(m().joint_index_by_short_name(s))];
  };
  // Mirror symmetry: sagittal torques equal, coronal ones opposite, and no squeeze between the
  // legs (the ground carries the weight as vertical forces under each sole).
  for (auto [l, r] : {std::pair{"LK", "RK"}, {"LH", "RH"}, {"LAL", "RAL"}})
    EXPECT_NEAR(at(l), at(r), 1e-12);
  EXPECT_NEAR(at("LLR"), -at("RLR"), 1e-12);
  EXPECT_LT(std::abs(at("LAR")), 1e-3);
  // Bent knees hold the body: the knee is the most loaded joint (thesis §13.2).
  for (const char* s : {"LH", "LAL", "LLR", "LAR"}) EXPECT_GT(std::abs(at("LK")), std::abs(at(s)));
}

TEST_F(Gravity, lever_rule_moves_the_load_to_the_foot_the_com_is_over) {
  RobotData d = make_robot_data(m());
  std::vector<double> tau(13);
  auto q = m().standing();
  // Lean the body left with the hip and ankle rolls (a sideways sway): the COM moves over the
  // left foot.
  for (const char* s : {"LLR", "RLR"})
    q[static_cast<size_t>(m().joint_index_by_short_name(s))] = -0.08;
  for (const char* s : {"LAR", "RAR"})
    q[static_cast<size_t>(m().joint_index_by_short_name(s))] = 0.08;
  gravity_torque(m(), d, q, Eigen::Matrix3d::Identity(), Support::kDoubleByCom, tau);
  // By hand: the share on the right is where the COM sits between the soles, along y.
  const double t =
      (d.p_P_com.y() - d.p_P_sole[kLeft].y()) / (d.p_P_sole[kRight].y() - d.p_P_sole[kLeft].y());
  EXPECT_GT(d.load_share[kLeft], 0.55);
  EXPECT_NEAR(d.load_share[kRight], t, 1e-9);
  // Tilting the whole robot far to the left puts the COM beyond the left sole: all on the left.
  gravity_torque(m(), d, m().standing(), tilt(-0.5, 0.0), Support::kDoubleByCom, tau);
  EXPECT_TRUE(d.split_clamped);
  EXPECT_DOUBLE_EQ(d.load_share[kLeft], 1.0);
}

TEST_F(Gravity, ground_reactions_balance_gravity_exactly) {
  RobotData d = make_robot_data(m());
  std::vector<double> tau(13);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 200; ++k) {
    const auto q = random_pose(m(), rng);
    const Eigen::Matrix3d R_WP = tilt(0.3 * std::sin(k), 0.3 * std::cos(k));
    for (Support s : {Support::kDoubleByCom, Support::kDoubleEqual, Support::kLeftFoot}) {
      gravity_torque(m(), d, q, R_WP, s, tau);
      const Eigen::Vector3d Mg =
          m().mass_kg * (R_WP.transpose() * Eigen::Vector3d(0, 0, -kGravity_m_s2));
      const Eigen::Vector3d f = d.f_P_ground[0] + d.f_P_ground[1] + Mg;
      const Eigen::Vector3d n = d.p_P_com.cross(Mg) + d.p_P_sole[0].cross(d.f_P_ground[0]) +
                                d.p_P_sole[1].cross(d.f_P_ground[1]) + d.n_P_ground[0] +
                                d.n_P_ground[1];
      EXPECT_LT(f.norm(), 1e-12);
      EXPECT_LT(n.norm(), 1e-12);
      EXPECT_NEAR(d.load_share[0] + d.load_share[1], 1.0, 1e-15);
    }
  }
}

TEST_F(Gravity, double_support_is_the_share_weighted_single_supports_in_the_sagittal_plane) {
  // With the feet side by side and the COM on the line between them, the split law's torques
  // are the single-support torques mixed by the shares for every joint whose axis is
  // perpendicular to that line's lever (the pitch joints): a separate check of the mixing.
  RobotData d = make_robot_data(m());
  std::vector<double> tl(13), tr(13), td(13);
  const auto& q = m().standing();
  gravity_torque(m(), d, q, Eigen::Matrix3d::Identity(), Support::kLeftFoot, tl);
  gravity_torque(m(), d, q, Eigen::Matrix3d::Identity(), Support::kRightFoot, tr);
  gravity_torque(m(), d, q, Eigen::Matrix3d::Identity(), Support::kDoubleEqual, td);
  for (const char* s : {"LH", "LK", "LAL", "RH", "RK", "RAL"}) {
    const auto j = static_cast<size_t>(m().joint_index_by_short_name(s));
    EXPECT_NEAR(td[j], 0.5 * tl[j] + 0.5 * tr[j], 1e-12) << s;
  }
}

TEST_F(Gravity, gravity_torque_allocates_nothing) {
  ASSERT_TRUE(rt::alloc_counting_active());
  RobotData d = make_robot_data(m());
  std::vector<double> q = m().standing(), tau(13);
  rt::AllocScope scope;
  for (int k = 0; k < 100; ++k) {
    q[3] += 1e-3;
    gravity_torque(m(), d, q, tilt(0.01 * k, 0.0), Support::kDoubleByCom, tau);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace poise::model
