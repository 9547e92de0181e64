#pragma once
// The look-up table from (where, which way, how hard) to a balancing pose (docs/method.md §8.1).
// Each entry is an offset from the standing pose in the description's joint order, so that a
// sagittal and a coronal push compose by adding their offsets. Loaded once from YAML
// (config/policy/pose_table.yaml, format in docs/policy.md); the entries for the right side
// are generated from the left ones by mirroring through the sagittal plane (l_* <-> r_*, roll
// and yaw negated). Lookups are RT-safe (array indexing only).

#include <array>
#include <cstdint>
#include <string>

#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimate.hpp"
#include "policy/balance/policy_joints.hpp"

namespace poise::policy {

enum class MagnitudeBin : uint8_t { kSoft = 0, kMedium, kHard };
inline constexpr int kBins = 3;

// Sagittal groups; the one-sided ones are written for the left side in the YAML.
enum class SagittalGroup : uint8_t {
  kChest = 0,
  kShoulderLeft,
  kShoulderRight,
  kThighLeft,
  kThighRight,
  kShinLeft,
  kShinRight
};
inline constexpr int kSagittalGroups = 7;
// Pushed from the front (the robot falls backwards, Estimate::sagittal_dir = -1) or from
// behind (it falls forwards, sagittal_dir = +1).
enum class SagittalDir : uint8_t { kFront = 0, kBehind };

enum class CoronalGroup : uint8_t { kShoulder = 0, kKnee };
inline constexpr int kCoronalGroups = 2;
// Pushed from the robot's left (it falls to its right, coronal_dir = -1) or right.
enum class CoronalSide : uint8_t { kFromLeft = 0, kFromRight };

class PoseTable {
 public:
  // RT-safe lookups.
  const JointVec& sagittal(SagittalGroup g, SagittalDir d, MagnitudeBin b) const {
    return sag_[static_cast<int>(g)][static_cast<int>(d)][static_cast<int>(b)];
  }
  const JointVec& coronal(CoronalGroup g, CoronalSide s, MagnitudeBin b) const {
    return cor_[static_cast<int>(g)][static_cast<int>(s)][static_cast<int>(b)];
  }
  MagnitudeBin sagittal_bin(double tau_Nm) const { return bin(tau_Nm, sag_edges_Nm_); }
  MagnitudeBin coronal_bin(double tau_Nm) const { return bin(tau_Nm, cor_edges_Nm_); }

  // Which group a classified region selects in each plane; regions of the other plane (and
  // kNone, and the undefined R8) select the plane's default group (chest, shoulder).
  static SagittalGroup sagittal_group(PushRegion r);
  static CoronalGroup coronal_group(PushRegion r);
  static SagittalDir sagittal_dir(int8_t fall_dir) {
    return fall_dir > 0 ? SagittalDir::kBehind : SagittalDir::kFront;
  }
  static CoronalSide coronal_side(int8_t fall_dir) {
    return fall_dir > 0 ? CoronalSide::kFromRight : CoronalSide::kFromLeft;
  }

  // Setters for programs that build or optimise a table (poise-ga poses); not RT.
  JointVec& sagittal_mut(SagittalGroup g, SagittalDir d, MagnitudeBin b) {
    return sag_[static_cast<int>(g)][static_cast<int>(d)][static_cast<int>(b)];
  }
  JointVec& coronal_mut(CoronalGroup g, CoronalSide s, MagnitudeBin b) {
    return cor_[static_cast<int>(g)][static_cast<int>(s)][static_cast<int>(b)];
  }
  std::array<double, 2> sag_edges_Nm_{0.8, 1.6};  // soft | medium | hard
  std::array<double, 2> cor_edges_Nm_{0.5, 1.0};

 private:
  static MagnitudeBin bin(double tau_Nm, const std::array<double, 2>& e) {
    return tau_Nm < e[0] ? MagnitudeBin::kSoft
                         : (tau_Nm < e[1] ? MagnitudeBin::kMedium : MagnitudeBin::kHard);
  }
  std::array<std::array<std::array<JointVec, kBins>, 2>, kSagittalGroups> sag_{};
  std::array<std::array<std::array<JointVec, kBins>, 2>, kCoronalGroups> cor_{};
};

// The mirror image of a joint offset through the sagittal plane.
JointVec mirrored(const PolicyJoints& pj, const JointVec& dq_rad);

// Reads the table; every (group, direction, bin) written for the left side must be present,
// and standing + offset must lie within the joint limits. Entries with `pelvis:` / `lift_m:`
// are solved through the leg IK (pelvis_shift.hpp) and need the robot model. Throws
// ConfigError. Not RT.
PoseTable load_pose_table(const std::string& path, const PolicyJoints& pj,
                          const model::RobotModel* model = nullptr);

// Writes the table in the same format (left-side entries only; the right side is generated
// again on load). Not RT.
std::string pose_table_yaml(const PoseTable& t, const PolicyJoints& pj);

const char* to_string(SagittalGroup g);
const char* to_string(CoronalGroup g);
const char* to_string(MagnitudeBin b);

}  // namespace poise::policy
