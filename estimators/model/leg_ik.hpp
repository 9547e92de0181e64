#pragma once
// Closed-form inverse kinematics of one 6-DOF leg by the method of Ali et al. (2010)
// (docs/method.md §10): solved from the foot back to the hip. The knee from the hip–ankle distance,
// the ankle pitch and roll from the hip centre seen in the foot frame, then hip yaw, roll and pitch
// from the rotation that remains (R_hip = Rz(q1) Rx(q2) Ry(q3)). RT-safe: no allocation, no
// exceptions; an unreachable target or one that only solutions outside the joint limits reach is
// reported in the status, and the angles are never clipped to make it fit.
//
// Branches: the knee bends forward (q4 >= 0) or backward; the ankle solution has the hip above
// the ankle in the foot frame or below it (roll + pi); the hip has cos(q2) >= 0 or < 0. So a
// reachable target has 8 solutions (4 per knee branch), all listed by leg_inverse_all.

#include <array>
#include <cstdint>

#include "estimators/model/pose.hpp"
#include "estimators/model/robot_model.hpp"

namespace poise::model {

enum class IkStatus : uint8_t {
  kOk,             // q_out reaches the target and is within the joint limits
  kUnreachable,    // hip–ankle distance outside [|thigh - shin|, thigh + shin]; q_out untouched
  kOutsideLimits,  // reachable, but every solution of the requested branch leaves a joint's
                   // limits; q_out holds the preferred (unclipped) solution
  kSingular,       // hip roll at ±90°: yaw and pitch not unique; q_out reaches the target with
                   // hip yaw = 0
};

const char* to_string(IkStatus s);

enum class KneeBranch : uint8_t {
  kForward,   // q_knee >= 0 (the human knee)
  kBackward,  // q_knee <= 0
  kAny,       // forward first, then backward
};

// All solutions for X_PF (foot link frame in the pelvis frame): writes up to 8 into out (forward
// knee first: [ankle up/hip+, ankle up/hip-, ankle down/hip+, ankle down/hip-], then the same
// with the knee backward) and returns how many (0 when unreachable, 8 otherwise). Angles are
// wrapped to (-pi, pi].
int leg_inverse_all(const RobotModel& model, int leg, const Pose& X_PF,
                    std::array<LegAngles, 8>& out, bool& singular);

// The first solution within the joint limits on the requested knee branch.
IkStatus leg_inverse(const RobotModel& model, int leg, const Pose& X_PF, LegAngles& q_out,
                     KneeBranch knee = KneeBranch::kAny);

bool within_limits(const RobotModel& model, int leg, const LegAngles& q_leg_rad);

}  // namespace poise::model
