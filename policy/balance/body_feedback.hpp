#pragma once
// poise's body feedback (FeedbackSettings): joint offsets from the IMU's tilt and rate that damp
// the body's sway while a push is countered, held and returned from. The IMU signals are taken
// in the URDF's joint senses (imu_axes.hpp), the tilt against the standing tilt, which is
// low-passed while the controller stands (so the IMU's mounting and bias errors cancel).
// RT-safe: no allocation after construction.

#include "estimators/push/estimate.hpp"
#include "policy/balance/imu_axes.hpp"
#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/push_height.hpp"

namespace poise::policy {

class BodyFeedback final {
 public:
  explicit BodyFeedback(const FeedbackSettings& s) : s_(s) {}
  void reset() { ref_ = TiltReference{}; }
  // While standing: follows the standing tilt.
  void track_standing(const Estimate& est, double dt_s) {
    ref_.track(est, dt_s, s_.tilt_ref_tau_s);
  }
  // Adds the feedback offsets to q_d (both legs alike). boost: within boost_s of a push's
  // detection; the extra ankle damping (push_ankle_kd_pitch) is on only once the push is known
  // to be high, and a low one keeps low_push_ankle_gain of the ankle damping.
  void add(const PolicyJoints& pj, const Estimate& est, bool boost, PushHeight height,
           JointVec& q_d) const;

 private:
  FeedbackSettings s_;
  TiltReference ref_;
};

}  // namespace poise::policy
