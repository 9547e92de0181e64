#include "policy/balance/imu_pd_controller.hpp"

#include <algorithm>
#include <cmath>

namespace poise::policy {

namespace {

// The standing tilt's low-pass while the baseline stands (as poise's feedback default).
constexpr double kTiltRefTau_s = 0.5;

// Shared by the baselines: the state report with the transition reason.
void report(BalanceState& state, BalanceState next, TransitionReason why, PolicyOutput& out) {
  out.prev_state = state;
  out.transition = next != state;
  out.reason = out.transition ? why : TransitionReason::kNone;
  state = next;
  out.state = state;
}

double dt_since(int64_t& last_t_ns, int64_t t_ns) {
  const double dt = t_ns > last_t_ns ? static_cast<double>(t_ns - last_t_ns) * 1e-9 : 0.0;
  if (t_ns > last_t_ns) last_t_ns = t_ns;
  return dt;
}

}  // namespace

ImuPdController::ImuPdController(const PolicyJoints& pj, const PolicyConfig& cfg, PdStrategy s,
                                 const model::RobotModel* step_robot)
    : pj_(pj), cfg_(cfg), pd_(s == PdStrategy::kAnkle ? cfg.ankle : cfg.hip), strategy_(s) {
  limiter_.init(pj_, cfg_.limits);
  if (step_robot)
    step_ = std::make_unique<CaptureStep>(*step_robot, pj_, cfg_.step,
                                          cfg_.limits.servo_speed_radps, false);
}

void ImuPdController::step(const Estimate& est, const SensorFrame&, int64_t t_ns,
                           PolicyOutput& out) {
  if (!started_) started_ = true, last_t_ns_ = t_ns;
  const double dt_s = dt_since(last_t_ns_, t_ns);
  // During a step and its return the fall flag is what the step answers (pose_controller.cpp).
  const bool step_busy = step_ && (step_->active() || after_step_);
  const uint32_t unsafe_bits = step_busy ? (kEstimateUnsafe & ~kEstFallen) : kEstimateUnsafe;
  const bool fallen = (est.flags & kEstFallen) != 0 && !step_busy;
  const bool unsafe = (est.flags & unsafe_bits) != 0;
  valid_cycles_ = unsafe ? 0 : valid_cycles_ + 1;

  JointVec q_d = pj_.standing_rad;
  double speed = cfg_.limits.servo_speed_radps;
  bool outside = false;
  if (step_) {
    if (state_ == BalanceState::kStanding && !unsafe) step_->track_standing(est, dt_s);
    outside = step_->check(est);
  }
  if (step_ && state_ != BalanceState::kSafe && !unsafe && after_step_) {
    // The step handed the legs back at the standing pose: the command closes in on it.
    const bool at = limiter_.reached(pj_.standing_rad, cfg_.ret.at_stance_rad);
    report(state_, at ? BalanceState::kStanding : BalanceState::kReturning,
           TransitionReason::kBackAtStance, out);
    if (at) after_step_ = false;
    speed = cfg_.ret.settle_speed_radps;
  } else if (step_ && state_ != BalanceState::kSafe && !unsafe && (step_->active() || outside)) {
    // The stance leg keeps the ankle damping; the step writes the legs after it.
    const double m = pd_.max_rad;
    const double pitch = std::clamp(pd_.kp_pitch * (pitch_tilt_rad(est) - ref_.pitch_rad) +
                                        pd_.kd_pitch * pitch_rate_radps(est),
                                    -m, m);
    const int pitch_slot = strategy_ == PdStrategy::kAnkle ? kAnklePitch : kHipPitch;
    for (int leg = 0; leg < 2; ++leg) q_d[pj_.leg[leg][pitch_slot]] += pitch;
    const StepEvent ev = step_->update(est, !step_->active(), dt_s, q_d);
    switch (ev) {
      case StepEvent::kStarted:
        report(state_, BalanceState::kStepping, TransitionReason::kCaptureOutside, out);
        break;
      case StepEvent::kPlaced:
        report(state_, BalanceState::kLanding, TransitionReason::kFootPlaced, out);
        break;
      case StepEvent::kLanded:
      case StepEvent::kLandedTimeout:
        report(state_, BalanceState::kReturning,
               ev == StepEvent::kLanded ? TransitionReason::kLandedStill
                                        : TransitionReason::kLandedTimeout,
               out);
        break;
      case StepEvent::kDone:
        step_->release();
        after_step_ = true;
        report(state_, BalanceState::kReturning, TransitionReason::kNone, out);
        break;
      case StepEvent::kNone:
        report(state_, state_, TransitionReason::kNone, out);
        break;
    }
    out.progress = 0;
  } else if (state_ == BalanceState::kSafe) {
    const bool back = valid_cycles_ >= cfg_.safe.recover_cycles &&
                      limiter_.reached(pj_.standing_rad, cfg_.ret.at_stance_rad);
    report(state_, back ? BalanceState::kStanding : BalanceState::kSafe,
           TransitionReason::kEstimateRecovered, out);
    speed = cfg_.safe.speed_radps;
  } else if (unsafe) {
    report(state_, BalanceState::kSafe,
           fallen ? TransitionReason::kFallen : TransitionReason::kEstimateInvalid, out);
    speed = cfg_.safe.speed_radps;
    if (step_) step_->reset(), after_step_ = false;
  } else {
    const double m = pd_.max_rad;
    if (state_ == BalanceState::kStanding) ref_.track(est, dt_s, kTiltRefTau_s);
    const double pitch = std::clamp(pd_.kp_pitch * (pitch_tilt_rad(est) - ref_.pitch_rad) +
                                        pd_.kd_pitch * pitch_rate_radps(est),
                                    -m, m);
    const double roll = std::clamp(
        pd_.kp_roll * (roll_tilt_rad(est) - ref_.roll_rad) + pd_.kd_roll * roll_rate_radps(est), -m,
        m);
    const int pitch_slot = strategy_ == PdStrategy::kAnkle ? kAnklePitch : kHipPitch;
    const int roll_slot = strategy_ == PdStrategy::kAnkle ? kAnkleRoll : kHipRoll;
    for (int leg = 0; leg < 2; ++leg) {
      q_d[pj_.leg[leg][pitch_slot]] += pitch;
      q_d[pj_.leg[leg][roll_slot]] += roll;
    }
    const bool acting = std::max(std::abs(pitch), std::abs(roll)) > 0.01;
    const BalanceState next = acting ? BalanceState::kCountering : BalanceState::kStanding;
    report(state_, next, acting ? TransitionReason::kPushDetected : TransitionReason::kBackAtStance,
           out);
    out.progress = m > 0 ? std::max(std::abs(pitch), std::abs(roll)) / m : 0.0;
  }
  limiter_.step(q_d, dt_s, speed);
  if (state_ != BalanceState::kCountering) out.progress = 0;
  out.t_ns = t_ns;
  out.n_joints = static_cast<uint16_t>(pj_.nq);
  out.q_target_rad = limiter_.command();
}

PassiveController::PassiveController(const PolicyJoints& pj, const PolicyConfig& cfg) : pj_(pj) {
  limiter_.init(pj_, cfg.limits);
}

void PassiveController::step(const Estimate& est, const SensorFrame&, int64_t t_ns,
                             PolicyOutput& out) {
  if (!started_) started_ = true, last_t_ns_ = t_ns;
  const double dt_s = dt_since(last_t_ns_, t_ns);
  const bool fallen = (est.flags & kEstFallen) != 0;
  const bool unsafe = (est.flags & kEstimateUnsafe) != 0;
  report(state_, unsafe ? BalanceState::kSafe : BalanceState::kStanding,
         unsafe ? (fallen ? TransitionReason::kFallen : TransitionReason::kEstimateInvalid)
                : TransitionReason::kEstimateRecovered,
         out);
  limiter_.step(pj_.standing_rad, dt_s, 1e9);
  out.t_ns = t_ns;
  out.progress = 0;
  out.n_joints = static_cast<uint16_t>(pj_.nq);
  out.q_target_rad = limiter_.command();
}

}  // namespace poise::policy
