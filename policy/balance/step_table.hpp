#pragma once
// The step table: answers to hard high pushes found by optimisation in the simulated robot
// (`poise-ga steps`, docs/ga.md), played open loop by poise (docs/policy.md, "Step answers").
// A feet-down pose cannot hold twice passive's chest push; an optimised motion in which one leg
// lunges out and lands away from where it stood can. An answer is a short piece-wise linear
// trajectory of joint offsets from the standing pose, timed from the step's decision:
//
//   key 0: the lunge     (reached at keys[0].t_s: the foot is placed; stepping -> landing)
//   key 1: the landing    (held or adjusted until keys[1].t_s; landing -> returning)
//   key 2..: the return   (the last key is the standing pose: every offset zero)
//
// The command moves linearly from the standing pose at t = 0 to key 0, then from key to key.
// The stance leg plays its keys too: no body feedback while the answer owns the legs, because the
// answer was optimised open loop and feedback on a stance ankle during a swing answers the
// swing's own jolt (docs/policy.md, "Why the step does not catch").
//
// The decision (the same rule in the policy and in the optimiser): a push from the front or
// from behind (the estimate's sagittal_dir) judged high (push_height.hpp), whose pitch rate
// towards the fall reaches trigger_radps within trigger_window_s of the push's detection; or a
// push from the side whose roll rate (either way: coronal_dir) reaches the same trigger, the
// side group chosen by the same height test in the coronal plane (high: side_shoulder, R9;
// low: side_knee, R10; the region itself is classified only 0.2 s after the onset), and the side
// the push came from by the two together (push_side: a push at the side of the knee knocks the
// legs away and tips the torso towards the push). An
// open-loop answer holds one range of push sizes only (docs/policy.md, "What a pose answer can
// do"), and the push's size is not known then; how fast the body tips is. So each answer has a
// band of rise times: from the last cycle the rate was below early_radps to the trigger. A rise outside every band of the direction plays nothing (the stance answers the
// push). Side answers are written for a push from the left (the robot falls to its right, as
// the pose table's one-sided groups); the answers from the right are their mirror image through
// the sagittal plane (l_* <-> r_*, roll and yaw negated), made by the loader.
//
// Model/data: the table is loaded once (not RT) and constant; answer_offset() is RT-safe and
// allocation-free.

#include <array>
#include <cstdint>
#include <string>

#include "policy/balance/policy_joints.hpp"
#include "policy/balance/pose_table.hpp"  // CoronalGroup, CoronalSide, mirrored()

namespace poise::policy {

inline constexpr int kMaxStepKeys = 8;
inline constexpr int kMaxAnswers = 4;  // per direction

struct StepKey {
  double t_s = 0.0;   // reached this long after the decision. Unit: [s]
  JointVec dq_rad{};  // offset from the standing pose, description order. Unit: [rad]
};

struct StepAnswer {
  bool present = false;
  double rise_min_s = 0.0, rise_max_s = 0.0;  // played for rise times in [min, max). Unit: [s]
  int n_keys = 0;  // >= 3: the lunge, the landing, ..., the standing pose
  std::array<StepKey, kMaxStepKeys> keys{};
  double length_s() const { return n_keys > 0 ? keys[n_keys - 1].t_s : 0.0; }
};

// Pushed from the front (falling backwards, sagittal_dir -1) or from behind (+1).
enum class StepDir : uint8_t { kFront = 0, kBehind };

using StepAnswers = std::array<StepAnswer, kMaxAnswers>;  // one direction's, bands apart

struct StepTable {
  double trigger_radps = 0.0;  // pitch rate towards the fall that starts an answer. Unit: [rad/s]
  double early_radps = 0.0;    // the rise time starts when the rate was last below this
  double trigger_window_s = 0.0;  // ... within this of the push's detection. Unit: [s]
  std::array<StepAnswers, 2> chest{};  // by StepDir
  // By CoronalGroup, then CoronalSide; [g][kFromRight] is the mirror of [g][kFromLeft].
  std::array<std::array<StepAnswers, 2>, kCoronalGroups> side{};
  // RT-safe. The answer for a fall direction (Estimate::sagittal_dir) and rise time, nullptr if
  // none.
  const StepAnswer* answer(int8_t sagittal_dir, double rise_s) const {
    if (sagittal_dir == 0) return nullptr;
    for (const StepAnswer& a : chest[sagittal_dir < 0 ? 0 : 1])
      if (a.present && rise_s >= a.rise_min_s && rise_s < a.rise_max_s) return &a;
    return nullptr;
  }
  bool has(int8_t sagittal_dir) const {
    return sagittal_dir != 0 && chest[sagittal_dir < 0 ? 0 : 1][0].present;
  }
  // RT-safe. The side answer for a group, the side the push came from and a rise time, nullptr
  // if none.
  const StepAnswer* side_answer(CoronalGroup g, CoronalSide from, double rise_s) const {
    for (const StepAnswer& a : side[static_cast<int>(g)][static_cast<int>(from)])
      if (a.present && rise_s >= a.rise_min_s && rise_s < a.rise_max_s) return &a;
    return nullptr;
  }
  // RT-safe. The side a push came from, by the way the torso tips (Estimate::coronal_dir: +1
  // towards the robot's left) and the push's height: a high push tips the torso away from its
  // side, a low one (the legs driven out from under it) towards it.
  static CoronalSide push_side(int8_t coronal_dir, bool high) {
    return (coronal_dir < 0) == high ? CoronalSide::kFromLeft : CoronalSide::kFromRight;
  }
  bool has_side() const {
    for (const auto& g : side)
      if (g[0][0].present) return true;
    return false;
  }
};

// Which of a table's lists an answer belongs to: a chest direction, or a side group and the side
// the push came from. For the programs that find and check answers (poise-ga steps); not RT.
struct StepSlot {
  bool side = false;
  StepDir dir = StepDir::kFront;                  // chest
  CoronalGroup group = CoronalGroup::kShoulder;  // side
  CoronalSide from = CoronalSide::kFromLeft;
  std::string name() const;  // "front", "behind", "side_shoulder from_left", ...
  StepAnswers& of(StepTable& t) const;
  const StepAnswer* answer(const StepTable& t, double rise_s) const;
};

// Not RT. Rewrites every side answer from the right as the mirror image of the one from the left
// (the loader does this; a program that changes a left answer calls it too).
void mirror_side_answers(StepTable& t, const PolicyJoints& pj);

// Not RT. Throws ConfigError(path, field, reason): unknown fields, an unknown group, a direction
// not of the group's plane (side groups: only from_left), more than kMaxAnswers answers
// for a direction or overlapping bands, fewer than 3 or more than kMaxStepKeys keys, times not
// increasing from > 0, the last key not the standing pose, standing + offset outside the joint
// limits, an unknown joint.
StepTable load_step_table(const std::string& path, const PolicyJoints& pj);
// The table in the format load_step_table reads (6 significant digits), after `header` (comment
// lines, each starting with '#'); side answers from the left only. Not RT.
std::string step_table_yaml(const StepTable& t, const PolicyJoints& pj, const std::string& header);

// RT-safe, allocation-free. The answer's offset t_s after the decision into dq (nq entries):
// linear from zero at 0 to key 0, then key to key; the last key's after the end.
void answer_offset(const StepAnswer& a, int nq, double t_s, JointVec& dq);
// Which part of the answer t_s is in: 0 the lunge, 1 the landing, 2 the return, 3 done.
int answer_part(const StepAnswer& a, double t_s);

}  // namespace poise::policy
