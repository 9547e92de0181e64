#pragma once
// The joints as the policy sees them: names, limits, the standing pose and where each leg
// joint sits in the description's joint order. A view of the robot model (policy_joints), so
// that the policy's joint-space stages need nothing but this table and cannot read the robot
// description by other rules; constant after start-up.

#include <array>
#include <string>
#include <vector>

#include "drivers/io/sensor_frame.hpp"
#include "estimators/model/robot_model.hpp"

namespace poise::policy {

using JointVec = std::array<double, kMaxJoints>;

inline constexpr int kLegLeft = model::kLeft;
inline constexpr int kLegRight = model::kRight;
// Leg joint slots, hip to foot: the model's one leg-joint ordering.
using LegSlot = model::LegJoint;
using model::kAnklePitch;
using model::kAnkleRoll;
using model::kHipPitch;
using model::kHipRoll;
using model::kHipYaw;
using model::kKnee;
inline constexpr int kLegSlots = model::kLegJoints;

struct PolicyJoints {
  int nq = 0;
  std::vector<std::string> names;  // the description's joint order
  JointVec lower_rad{}, upper_rad{};  // the model's limits (the URDF's within the servo's reach)
  JointVec velocity_radps{};          // the URDF's velocity limit (servo speed)
  JointVec standing_rad{};            // the robot YAML's "standing" pose, within the limits
  std::array<std::array<int, kLegSlots>, 2> leg{};  // joint index per leg and slot
  int waist_yaw = -1;
  // Index of the mirrored joint (l_* <-> r_*, itself otherwise) and the sign a value takes
  // when mirrored through the sagittal plane (-1 for roll and yaw joints, +1 for pitch).
  std::array<int, kMaxJoints> mirror{};
  JointVec mirror_sign{};

  int index(const std::string& name) const;  // -1 if absent. Not RT.
};

// The policy's view of a loaded robot model. Throws ConfigError when a joint has no mirrored
// twin or no velocity limit. Not RT.
PolicyJoints policy_joints(const model::RobotModel& robot);
// load_robot_model(robot_yaml_path), then policy_joints. Not RT.
PolicyJoints load_policy_joints(const std::string& robot_yaml_path);

}  // namespace poise::policy
