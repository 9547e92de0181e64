#pragma once
// The joint torques that move the robot along its joint trajectory with the feet on the ground
// (inverse dynamics by d'Alembert): each link's inertial force −m·a at its centre of mass and
// moment −(I·ω̇ + ω × I·ω) are loads like its weight, and the feet carry their sum in the
// gravity split's shares (gravity.hpp), so the same moment sums give the torques:
//   tau_j = -a_j · [ Σ_{i in child subtree} ((c_i - p_j) × F_i + N_i) + (s_k - p_j) × f_k + n_k ]
// with f_k = -w_k Σ F, n_k = -w_k r, r = Σ (c_i × F_i + N_i) - (w_L s_L + w_R s_R) × Σ F.
// With F_i = m_i g and N_i = 0 this is gravity_torque exactly (tested); with the inertial loads it
// is the torque the servos add to move the limbs (and what their currents carry for it).
//
// The accelerations come from the pose sequence itself: each link's centre of mass and
// orientation in each foot's frame (a foot that stays flat on the floor is an inertial frame),
// differenced twice over the sample period; the two feet's estimates are blended by their load
// shares (the foot that carries the robot is the one that stays put). Needs forward kinematics,
// center_of_mass and support_split on the same data first (gravity_torque does all three).
//
// Model/data split: InertialTorque holds the history (sized once by init, not RT); step() is
// RT-safe: no allocation, no exceptions.

#include <array>
#include <span>
#include <vector>

#include "estimators/model/robot_data.hpp"
#include "estimators/model/robot_model.hpp"

namespace poise::model {

// Joint torques from per-link loads F_P (force at the link's centre of mass) and N_P (moment),
// both in P, with the feet carrying their sum in data.load_share (support_split first).
// sum_F, sum_M: working memory of size links. RT-safe.
void load_torque(const RobotModel& model, const RobotData& data,
                 std::span<const Eigen::Vector3d> F_P, std::span<const Eigen::Vector3d> N_P,
                 std::span<Eigen::Vector3d> sum_F, std::span<Eigen::Vector3d> sum_M,
                 std::span<double> tau_Nm);

class InertialTorque final {
 public:
  // Not RT: sizes the history for the model.
  void init(const RobotModel& model);
  // Forget the history (the next two samples give zero torque).
  void reset();
  // RT-safe. Adds the torque that accelerates the links along the last three poses (data, from
  // gravity_torque this cycle) to tau_Nm (size nq); dt_s the time since the previous pose.
  // Before three samples, or with dt_s <= 0, adds nothing.
  void step(const RobotModel& model, const RobotData& data, double dt_s, std::span<double> tau_Nm);

 private:
  struct Sample {  // every link in one foot's frame
    std::vector<Eigen::Vector3d> c;  // centre of mass
    std::vector<Eigen::Matrix3d> R;  // orientation
  };
  std::array<std::array<Sample, 3>, 2> hist_;  // [foot][newest, previous, oldest]
  std::array<std::vector<Eigen::Vector3d>, 2> omega_prev_;  // [foot][link] angular velocity
  std::vector<Eigen::Vector3d> F_P_, N_P_, sum_F_, sum_M_;
  std::vector<double> tau_;
  int n_ = 0;  // samples seen, up to 3
};

}  // namespace poise::model
