#pragma once
// The policy's own trajectory shaping: moves the previous command towards the desired one by at
// most speed * dt per joint (the policy's chosen speed, capped by the joint's) and keeps it a
// margin inside the joint limits (the robot model's, through PolicyJoints). Because the previous
// command is inside the limits, the clamped result never moves further than the rate limit
// allows, so both hold together whatever the desired vector is (NaN included: such a joint holds
// its last command). It is not the last guard: the pipeline's output limiter is, with the same
// model limits and no margin, so this one's margin keeps the policy clear of it.

#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"

namespace poise::policy {

class JointLimiter final {
 public:
  // Not RT.
  void init(const PolicyJoints& pj, const LimitSettings& s);
  // RT-safe. The command the servos are assumed to hold; clamped into the limits.
  void reset(const JointVec& q_rad);
  // RT-safe. speed_radps is further capped by each joint's own limit; dt_s by max_dt_s.
  void step(const JointVec& q_desired_rad, double dt_s, double speed_radps);

  const JointVec& command() const { return q_cmd_; }
  // True when every joint is within tol_rad of q_rad.
  bool reached(const JointVec& q_rad, double tol_rad) const;
  double lower(int i) const { return lo_[i]; }
  double upper(int i) const { return hi_[i]; }
  double speed(int i) const { return vmax_[i]; }
  double max_dt_s() const { return max_dt_s_; }
  int nq() const { return nq_; }

 private:
  int nq_ = 0;
  JointVec lo_{}, hi_{}, vmax_{}, q_cmd_{};
  double max_dt_s_ = 0.02;
};

}  // namespace poise::policy
