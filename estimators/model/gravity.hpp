#pragma once
// Centre of mass and gravity torque per joint (docs/method.md §4), the chain rooted at the stance
// feet. All functions are RT-safe: no allocation, no exceptions.
//
// Sign: tau_Nm[j] is the torque the servo of joint j must apply, about the URDF joint axis and
// on the URDF child link, to hold the robot still (what a rigid-body engine's inverse dynamics
// at rest returns). For joint j at p_j with axis a_j, on the side away from the ground:
//   tau_j = -a_j · sum_{i in j's URDF child subtree} (c_i - p_j) × m_i g
// (the swing leg, the waist), and for a joint of a leg that stands on the ground the child
// subtree also takes that foot's ground reaction (force f_k at the sole centre s_k, moment n_k):
//   tau_j = -a_j · [ sum_{i in child subtree} (c_i - p_j) × m_i g + (s_k - p_j) × f_k + n_k ].
// In single support on foot k (f_k = -M g, n_k = -(c - s_k) × M g) this is exactly docs/method.md
// §4's
//   tau_j = a_j · sum_{i above j} (c_i - p_j) × m_i g, the chain rooted at the stance foot.
//
// Double support is statically indeterminate; the split law (docs/robot.md): foot k carries the
// share w_k of the weight as a force at its sole centre, by the lever rule on the COM's ground
// projection between the soles,
//   t = (c - s_L)·(s_R - s_L) / |s_R - s_L|^2   (all projected on the plane normal to g),
//   w_R = clamp(t, 0, 1), w_L = 1 - w_R,  f_k = -w_k M g,
// and whatever moment the two forces leave (the COM ahead of or behind the line between the
// soles, or beyond a foot when clamped), r = (c - w_L s_L - w_R s_R) × M g, is carried by the
// feet in the same shares: n_k = -w_k r. This is an exact static equilibrium (checked against
// MuJoCo with one foot welded and the other's reaction applied), reduces to single support at
// w = 0 or 1, and puts no internal "squeeze" between the legs when the robot stands symmetric.

#include <span>

#include "estimators/model/robot_data.hpp"
#include "estimators/model/robot_model.hpp"

namespace poise::model {

inline constexpr double kGravity_m_s2 = 9.81;

enum class Support : uint8_t {
  kLeftFoot,     // single support on the left foot
  kRightFoot,    // single support on the right foot
  kDoubleByCom,  // both feet, share by the COM's position between them (the lever rule)
  kDoubleEqual,  // both feet, half each (the thesis's assumption, kept for comparison)
  kNone,         // neither: the pelvis held (the robot in a stand, its legs hanging)
};

// data.mc_subtree_P and data.p_P_com from data.X_PL (call forward_kinematics first).
void center_of_mass(const RobotModel& model, RobotData& data);

// data.p_P_sole, data.load_share, data.split_clamped and the ground reactions data.f_P_ground,
// data.n_P_ground for the support mode, given the pelvis orientation in the world R_WP (from
// the IMU). Needs center_of_mass first.
void support_split(const RobotModel& model, RobotData& data, const Eigen::Matrix3d& R_WP,
                   Support support);

// Forward kinematics, COM, split and gravity torques in one call: tau_Nm (size nq) for joint
// angles q_rad (size nq) and pelvis orientation R_WP. g_W = (0, 0, -kGravity_m_s2).
void gravity_torque(const RobotModel& model, RobotData& data, std::span<const double> q_rad,
                    const Eigen::Matrix3d& R_WP, Support support, std::span<double> tau_Nm);

}  // namespace poise::model
