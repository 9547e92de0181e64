#pragma once
// Poses that move the pelvis over feet that stay where they stood, flat on the floor: the leg
// joint offsets come from the robot model's closed-form leg IK (Ali et al., docs/method.md §10),
// solved once when the pose table is loaded. A pose-table entry says `pelvis: {...}` and optionally
// `lift_m: {left|right: m}` (docs/policy.md); its joint-space blend from standing then keeps the
// soles parallel to each other throughout (the offsets are linear in the blend and both legs'
// pitch and roll sums move together).

#include <array>
#include <string>

#include "estimators/model/robot_model.hpp"
#include "policy/balance/policy_joints.hpp"

namespace poise::policy {

// The pelvis's displacement relative to the standing pelvis frame (x forward, y left, z up),
// and each foot's lift off the floor. Units: [m], [rad].
struct PelvisShift {
  double x_m = 0, y_m = 0, z_m = 0;
  double roll_rad = 0, pitch_rad = 0;  // the pelvis's new orientation: Rx(roll) * Ry(pitch)
  std::array<double, 2> lift_m{};      // kLegLeft, kLegRight
};

// The joint offsets from the standing pose that realise the shift. Throws ConfigError(file,
// field, ...) when a foot target is unreachable or only reachable outside the joint limits.
// Not RT.
JointVec pelvis_shift_offsets(const model::RobotModel& model, const PolicyJoints& pj,
                              const PelvisShift& shift, const std::string& file,
                              const std::string& field);

}  // namespace poise::policy
