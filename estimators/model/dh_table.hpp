#pragma once
// The Denavit–Hartenberg description of one 6-joint leg (thesis §5, docs/method.md §10), derived
// from the URDF chain rather than typed in, so that it can never disagree with the robot
// description.
//
// Classic (distal) convention: frame i-1's z axis is joint i's axis and
//   X_{i-1,i}(q_i) = Rz(theta_offset_i + q_i) * Tz(d_i) * Tx(a_i) * Rx(alpha_i).
// The leg's pose is X_PF(q) = X_P0 * X_01(q_1) * ... * X_56(q_6) * X_6F, P the pelvis (root)
// frame, F the foot link's frame. z_i follows the URDF joint axis direction, so q_i is the URDF
// joint angle with the same sign.

#include <array>

#include "estimators/model/pose.hpp"

namespace poise::model {

struct DhRow {
  double theta_offset_rad = 0.0;  // joint angle of the DH frame when the URDF joint is at 0
  double d_m = 0.0;               // along z_{i-1}
  double a_m = 0.0;               // along x_i (the common normal)
  double alpha_rad = 0.0;         // about x_i, from z_{i-1} to z_i
};

struct DhTable {
  Pose X_P0;                  // base frame 0: on joint 1's axis, z_0 = that axis
  std::array<DhRow, 6> rows;  // row i-1 holds joint i
  Pose X_6F;                  // from frame 6 to the foot link's frame (constant)
};

// One joint's axis as a line in the pelvis frame at the zero pose.
struct AxisLine {
  Eigen::Vector3d point_P;
  Eigen::Vector3d direction_P;  // unit
};

// Derives the table from the six joint axes (hip to foot) at the zero pose and the foot frame's
// pose at the zero pose. Handles intersecting, skew and parallel consecutive axes. Not RT (only
// called while loading).
DhTable derive_dh_table(const std::array<AxisLine, 6>& axes, const Pose& X_PF_zero);

// X_PF(q) from the table. RT-safe: no allocation.
Pose dh_forward(const DhTable& table, const std::array<double, 6>& q_rad);

}  // namespace poise::model
