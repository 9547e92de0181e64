#pragma once
// The model's working memory: sized once from a RobotModel (make_robot_data), then filled by the
// per-cycle functions (kinematics.hpp, gravity.hpp) without allocating. One RobotData per
// thread that calls them; the RobotModel may be shared.

#include <vector>

#include "estimators/model/pose.hpp"
#include "estimators/model/robot_model.hpp"

namespace poise::model {

struct RobotData {
  // forward_kinematics: every link's frame in the root (pelvis) frame P. [links]
  std::vector<Pose> X_PL;
  // center_of_mass: sum of m_i * c_i over each link's subtree, in P (kg·m). [links]
  std::vector<Eigen::Vector3d> mc_subtree_P;
  // center_of_mass: the whole robot's centre of mass in P (m).
  Eigen::Vector3d p_P_com = Eigen::Vector3d::Zero();
  // support_split: sole centres in P, and the share of the weight each foot carries.
  std::array<Eigen::Vector3d, 2> p_P_sole{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> load_share{0.5, 0.5};  // kLeft, kRight; sums to 1 (0, 0 in a stand)
  // True when the COM's projection fell outside the segment between the soles and the share
  // was clamped to one foot (the robot is tipping over that foot's edge).
  bool split_clamped = false;
  // support_split: the ground's force on each foot at its sole centre (N) and the moment it
  // adds (N·m), in P. Zero for a foot that carries nothing.
  std::array<Eigen::Vector3d, 2> f_P_ground{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> n_P_ground{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

// Sizes every buffer for the model. Not RT (allocates).
RobotData make_robot_data(const RobotModel& model);

}  // namespace poise::model
