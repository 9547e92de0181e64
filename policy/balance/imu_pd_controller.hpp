#pragma once
// The IMU-driven baselines: a PD law on the estimator's tilt and rate, added to the
// standing pose at the ankles (ankle strategy: both ankle pitch and ankle roll joints) or at
// the hips (hip strategy: both hip pitch and hip roll joints):
//     offset = clamp(kp * (tilt - tilt_standing) + kd * rate, +-max_rad)
// per axis, in the URDF's joint senses (imu_axes.hpp: pitch about +y, roll about +x), so that
// positive gains are stabilising (adding d to an ankle or hip joint turns the body above it by
// -d). The standing tilt is low-passed while the controller stands (IMU mounting and bias
// errors cancel; the baseline holds the standing pose when nothing happens). No currents, no
// pose table. The same limiter and safe stance as the pose controller; the
// state is standing, or countering while the offset is larger than 0.01 rad.

#include <memory>

#include "policy/balance/capture_step.hpp"
#include "policy/balance/imu_axes.hpp"
#include "policy/balance/joint_limiter.hpp"
#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/policy_stage.hpp"

namespace poise::policy {

enum class PdStrategy : uint8_t { kAnkle, kHip };

// With a robot model (the imu_step baseline) it also takes poise's capture step
// (capture_step.hpp), decided from the IMU alone: the capture point from the tilt and rate, no
// push estimate. standing/countering -> stepping -> landing -> returning -> standing.
class ImuPdController final : public PolicyStage {
 public:
  ImuPdController(const PolicyJoints& pj, const PolicyConfig& cfg, PdStrategy strategy,
                  const model::RobotModel* step_robot = nullptr);
  void step(const Estimate& est, const SensorFrame& in, int64_t t_ns, PolicyOutput& out) override;
  const JointLimiter& limiter() const { return limiter_; }
  const CaptureStep* capture_step() const { return step_.get(); }
  // For diagnostics that give the step a state of their own (CaptureStep::set_truth).
  CaptureStep* capture_step() { return step_.get(); }

 private:
  PolicyJoints pj_;
  PolicyConfig cfg_;
  PdSettings pd_;
  PdStrategy strategy_;
  JointLimiter limiter_;
  TiltReference ref_;
  std::unique_ptr<CaptureStep> step_;
  bool after_step_ = false;  // the step is done; the command goes back to the stance
  BalanceState state_ = BalanceState::kStanding;
  int64_t last_t_ns_ = 0;
  bool started_ = false;
  int valid_cycles_ = 0;
};

// Holds the standing pose whatever happens (the passive baseline); safe on unsafe estimates
// only in what it reports, since its command is the safe stance already.
class PassiveController final : public PolicyStage {
 public:
  PassiveController(const PolicyJoints& pj, const PolicyConfig& cfg);
  void step(const Estimate& est, const SensorFrame& in, int64_t t_ns, PolicyOutput& out) override;

 private:
  PolicyJoints pj_;
  JointLimiter limiter_;
  BalanceState state_ = BalanceState::kStanding;
  int64_t last_t_ns_ = 0;
  bool started_ = false;
};

}  // namespace poise::policy
