#pragma once
// The last word on every servo command, and the one place the joint limits are enforced:
// within the joint limits, and no joint faster than its rate limit, whatever the stages before
// it computed (NaN included: the previous command is held, as the servo drivers hold their last
// pulse). The limits are the robot model's (RobotModel::joints: the URDF's within the servo's
// reach); the drivers only count what would have been out of range, they do not limit. RT-safe.

#include <array>
#include <cstdint>
#include <string>

#include "drivers/io/sensor_frame.hpp"

namespace poise::rt {

struct JointLimits {
  uint16_t n_joints = 0;
  std::array<double, kMaxJoints> q_min_rad{};
  std::array<double, kMaxJoints> q_max_rad{};
  std::array<double, kMaxJoints> v_max_radps{};  // > 0
};

struct LimiterStats {
  uint64_t position_clamps = 0;  // a target outside the joint range
  uint64_t rate_clamps = 0;      // a step faster than the rate limit
  uint64_t non_finite = 0;       // a NaN or infinite target (the previous command is held)
};

class OutputLimiter final {
 public:
  // Not RT-safe. Throws ConfigError (source, field, reason) for inconsistent limits.
  void init(const JointLimits& limits, const std::string& source);

  // RT-safe. Moves prev towards target by at most v_max·dt per joint, inside [q_min, q_max].
  // The first call (no previous command) only clamps to the range.
  void apply(const std::array<double, kMaxJoints>& target_rad, double dt_s, JointCommand& cmd);

  void reset() { have_prev_ = false; }
  const LimiterStats& stats() const { return stats_; }
  const JointLimits& limits() const { return limits_; }

 private:
  JointLimits limits_;
  std::array<double, kMaxJoints> prev_{};
  bool have_prev_ = false;
  LimiterStats stats_;
};

}  // namespace poise::rt
