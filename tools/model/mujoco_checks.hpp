#pragma once
// The robot model against MuJoCo 2.2.2 on the same URDF (only built with POISE_WITH_SIM):
//  - forward kinematics: every body's position and orientation, MuJoCo having loaded the URDF
//    itself (its own parser), root welded at the origin;
//  - gravity torques: MuJoCo's inverse dynamics at rest (qvel = qacc = 0) on the model re-rooted
//    at one foot (mjcf_export.hpp), gravity turned to match the base orientation, against
//    gravity_torque() with that foot as the single support; and double support: the same
//    foot-rooted MuJoCo model with the other foot's ground reaction (from the split law) applied
//    as an external wrench, minus J^T times that wrench, against gravity_torque() with
//    kDoubleByCom — from both feet. Not RT.

#include <cstdint>

#include "estimators/model/robot_model.hpp"

namespace poise::model {

struct FkVsMujoco {
  double max_pos_err_m = 0.0;
  double max_rot_err = 0.0;  // max |R_model - R_mujoco| element
  int bodies_compared = 0;
};

struct GravityVsMujoco {
  double max_err_Nm = 0.0;         // max of the two below
  double max_err_single_Nm = 0.0;  // single support, each foot
  double max_err_double_Nm = 0.0;  // double support by the COM split, rooted at each foot
  double max_abs_tau_Nm = 0.0;     // the scale the error is measured against
  int poses = 0;
};

// Throws std::runtime_error if MuJoCo cannot load the model.
FkVsMujoco fk_vs_mujoco(const RobotModel& model, int n_poses, uint64_t seed);
// max_tilt_rad: the base orientation is a random rotation up to this angle.
GravityVsMujoco gravity_vs_mujoco(const RobotModel& model, int n_poses, uint64_t seed,
                                  double max_tilt_rad = 0.3);

// The inertial torque (inertial_torque.hpp) against MuJoCo's inverse dynamics without gravity
// (qfrc_inverse = M(q)·q̈ + c(q, q̇)) on the model re-rooted at each foot in turn, with that foot
// as the single support, along a smooth random joint trajectory sampled every dt_s: the model's
// finite differences of the poses against the analytic q̇ and q̈ at the middle sample.
struct InertialVsMujoco {
  double max_err_Nm = 0.0;
  double max_abs_tau_Nm = 0.0;  // the scale the error is measured against
  int samples = 0;
};
InertialVsMujoco inertial_vs_mujoco(const RobotModel& model, int n_samples, uint64_t seed,
                                    double dt_s = 1e-4);

}  // namespace poise::model
