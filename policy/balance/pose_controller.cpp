#include "policy/balance/pose_controller.hpp"

#include <algorithm>
#include <cmath>

#include "policy/balance/damped_law.hpp"
#include "policy/balance/mult_law.hpp"

namespace poise::policy {

PoseController::PoseController(const PolicyJoints& pj, const PoseTable& table,
                               const PolicyConfig& cfg, bool thesis_law,
                               const model::RobotModel* robot, const StepTable* steps)
    : pj_(pj),
      table_(table),
      cfg_(cfg),
      feedback_(cfg.feedback),
      push_height_(cfg.feedback.low_push_window_s),
      use_feedback_(!thesis_law) {
  // poise stands with the sway preload (StanceSettings); the thesis's law stands as the thesis
  // did. Every pose, answer and return is an offset from this stance.
  if (!thesis_law) pj_.standing_rad = stance_command(pj_, cfg_.stance);
  if (thesis_law)
    law_ = std::make_unique<MultLaw>(cfg_.thesis, table_);
  else
    law_ = std::make_unique<DampedLaw>(cfg_.damped, table_);
  limiter_.init(pj_, cfg_.limits);
  if (robot && cfg_.step.enabled && cfg_.step.capture && !thesis_law)
    step_ = std::make_unique<CaptureStep>(*robot, pj_, cfg_.step, cfg_.limits.servo_speed_radps,
                                          true);
  if (steps && cfg_.step.enabled && !thesis_law) steps_ = *steps, have_steps_ = true;
  answer_height_ = PushHeightTest(cfg_.feedback.low_push_window_s);
  have_side_ = have_steps_ && steps_.has_side();
  roll_height_ = PushHeightTest(cfg_.feedback.low_push_window_s, HeightPlane::kCoronal);
  // The approach point is a posture, not just a side per joint: the leg joints move in a pattern
  // that keeps the soles flat and the trunk's lean unchanged (knee +a with hip and ankle pitch
  // -a/2 each: a slight squat; hip roll +a with ankle roll -a), mirror-symmetric between the legs
  // (roll and yaw mirrored), so going there pushes the body neither way. An offset all of one
  // sign (hip + knee + ankle pitch = 3a) would lean the trunk by 3a for the whole approach.
  static constexpr double kPattern[kLegSlots] = {1.0, 1.0, -0.5, 1.0, -0.5, -1.0};
  JointVec side{};
  for (int i = 0; i < pj_.nq; ++i) side[i] = 1.0;
  for (int leg = 0; leg < 2; ++leg)
    for (int s = 0; s < kLegSlots; ++s) {
      const int i = pj_.leg[leg][s];
      side[i] = kPattern[s] * (leg == kLegRight && pj_.mirror_sign[i] < 0 ? -1.0 : 1.0);
    }
  for (int i = 0; i < pj_.nq; ++i) {
    const double d = cfg_.ret.approach_side * side[i] * cfg_.ret.approach_rad;
    approach_[i] = pj_.standing_rad[i] + d;
    // A stance at a joint limit can only be approached from inside it.
    if (approach_[i] > limiter_.upper(i) || approach_[i] < limiter_.lower(i))
      approach_[i] = pj_.standing_rad[i] - d;
  }
}

void PoseController::desired(JointVec& q_d) const {
  q_d = pj_.standing_rad;
  const PlaneDrive& s = law_->plane(kSagittal);
  const PlaneDrive& c = law_->plane(kCoronal);
  if (s.engaged && s.progress > 0) {
    const JointVec& dq = table_.sagittal(PoseTable::sagittal_group(s.region),
                                         PoseTable::sagittal_dir(s.fall_dir), s.bin);
    for (int i = 0; i < pj_.nq; ++i) q_d[i] += s.progress * dq[i];
  }
  if (c.engaged && c.progress > 0) {
    const JointVec& dq = table_.coronal(PoseTable::coronal_group(c.region),
                                        PoseTable::coronal_side(c.fall_dir), c.bin);
    for (int i = 0; i < pj_.nq; ++i) q_d[i] += c.progress * dq[i];
  }
}

void PoseController::step(const Estimate& est, const SensorFrame& in, int64_t t_ns,
                          PolicyOutput& out) {
  if (!started_) {
    started_ = true;
    last_t_ns_ = t_ns;
    sm_.reset(t_ns);
    feedback_.reset();
    push_height_.clear();
    if (step_) step_->reset();
    answer_ = nullptr;
    answer_event_ = 0;
    crossed_ = onset_seen_ = decided_ = false;
    below_ns_ = cross_ns_ = onset_ns_ = t_ns;
    answer_height_.clear();
    roll_crossed_ = roll_decided_ = false;
    roll_below_ns_ = roll_cross_ns_ = t_ns;
    roll_height_.clear();
    decision_ = Decision{};
    // Start from where the servos are, when the hardware says so.
    if (in.joints.flags == 0 && in.joints.n_joints == pj_.nq) {
      JointVec q{};
      for (int i = 0; i < pj_.nq; ++i) q[i] = in.joints.q_rad[i];
      limiter_.reset(q);
    }
  }
  const double dt_s = t_ns > last_t_ns_ ? static_cast<double>(t_ns - last_t_ns_) * 1e-9 : 0.0;
  last_t_ns_ = t_ns > last_t_ns_ ? t_ns : last_t_ns_;

  BalanceSignals sig;
  // During a capture step and its return the estimator's fall flag (tilt or rate beyond its
  // bound) is what the step answers, not a reason to give up on it.
  const bool step_busy = answer_ != nullptr || (step_ && step_->active()) || after_step_;
  sig.fallen = (est.flags & kEstFallen) != 0 && !step_busy;
  sig.unsafe = (est.flags & (kEstimateUnsafe & ~kEstFallen)) != 0;
  valid_cycles_ = (sig.fallen || sig.unsafe) ? 0 : valid_cycles_ + 1;
  sig.recovered = valid_cycles_ >= cfg_.safe.recover_cycles &&
                  limiter_.reached(pj_.standing_rad, cfg_.ret.at_stance_rad);
  const BalanceState before = sm_.state();
  const double t_in_state_s = static_cast<double>(t_ns - sm_.since_ns()) * 1e-9;
  if (!sig.fallen && !sig.unsafe) law_->observe(est, before, t_in_state_s, sig);
  sig.at_stance = settling_ && limiter_.reached(pj_.standing_rad, cfg_.ret.at_stance_rad);
  if (step_) {
    if (before == BalanceState::kStanding) step_->track_standing(est, dt_s);
    const bool outside = step_->check(est);
    sig.step = outside && !step_busy && !sig.unsafe && !sig.fallen && before != BalanceState::kSafe;
    if (step_busy) sig.push = sig.rising = sig.release = false;
    sig.placed = step_event_ == StepEvent::kPlaced;
    sig.landed = step_event_ == StepEvent::kLanded;
    sig.landed_timeout = step_event_ == StepEvent::kLandedTimeout;
    step_event_ = StepEvent::kNone;
  }

  // A step-table answer (step_table.hpp): a push the currents detected (the estimator's onset),
  // judged high by the push-height test started there and by the torso's acceleration, whose
  // pitch rate reaches the table's trigger within trigger_window_s of the onset; the rise time to
  // that crossing (from the last cycle below early_radps) picks the answer. Decided once a push. The crossing is watched in
  // every state: the damped law's own onset (its 1 N·m) often comes after it.
  const StepAnswer* answer_due = nullptr;
  if (have_steps_ && !step_busy) {
    const double rate = std::isfinite(est.pitch_rate_radps) ? est.pitch_rate_radps : 0.0;
    if (est.push_onset) {
      onset_ns_ = t_ns, onset_seen_ = true, decided_ = roll_decided_ = false;
      answer_height_.start(t_ns);
    }
    if (onset_seen_) answer_height_.observe(est, t_ns, dt_s);
    if (std::abs(rate) < steps_.early_radps) {
      below_ns_ = t_ns;
      crossed_ = false;
    } else if (!crossed_ && std::abs(rate) >= steps_.trigger_radps) {
      crossed_ = true, cross_ns_ = t_ns;
      cross_rise_s_ = static_cast<double>(t_ns - below_ns_) * 1e-9;
    }
    const double window_s = steps_.trigger_window_s;
    // A shove low on the legs tips the torso as fast as a chest push, and the height test's
    // integral over its first 10 ms often reads it high; the torso's own acceleration tells
    // them apart (StepSettings::answer_high_mps2).
    const double accel_towards_fall = std::isfinite(est.accel_fwd_mps2)
                                          ? est.accel_fwd_mps2 * est.sagittal_dir
                                          : 0.0;
    // One plane decides a push: the first whose rate crosses (a push from the side also pitches
    // the torso, later, and a chest answer is no answer to it).
    if (onset_seen_ && !decided_ && !roll_decided_ && crossed_ && !sig.unsafe && !sig.fallen &&
        (before == BalanceState::kStanding || before == BalanceState::kCountering ||
         before == BalanceState::kHolding) &&
        static_cast<double>(t_ns - onset_ns_) * 1e-9 <= window_s &&
        static_cast<double>(t_ns - cross_ns_) * 1e-9 <= window_s &&
        answer_height_.verdict() == PushHeight::kHigh && rate * est.sagittal_dir > 0 &&
        accel_towards_fall >= cfg_.step.answer_high_mps2) {
      decided_ = true;
      answer_due = steps_.answer(est.sagittal_dir, cross_rise_s_);
      decision_ = {false, answer_due != nullptr, cross_rise_s_};
    }
    // From the side: the same rule on the roll rate (towards the robot's left, the sense of
    // coronal_dir; either way, the height verdict and the tip give the push's side), unless the
    // pitch rate has already decided an answer this cycle.
    if (have_side_) {
      const double roll_left =
          std::isfinite(est.roll_rate_radps) ? -est.roll_rate_radps : 0.0;
      if (est.push_onset) roll_height_.start(t_ns);
      if (onset_seen_) roll_height_.observe(est, t_ns, dt_s);
      if (std::abs(roll_left) < steps_.early_radps) {
        roll_below_ns_ = t_ns;
        roll_crossed_ = false;
      } else if (!roll_crossed_ && std::abs(roll_left) >= steps_.trigger_radps) {
        roll_crossed_ = true, roll_cross_ns_ = t_ns;
        roll_rise_s_ = static_cast<double>(t_ns - roll_below_ns_) * 1e-9;
      }
      const PushHeight h = roll_height_.verdict();
      if (answer_due == nullptr && onset_seen_ && !decided_ && !roll_decided_ && roll_crossed_ &&
          !sig.unsafe && !sig.fallen &&
          (before == BalanceState::kStanding || before == BalanceState::kCountering ||
           before == BalanceState::kHolding) &&
          static_cast<double>(t_ns - onset_ns_) * 1e-9 <= window_s &&
          static_cast<double>(t_ns - roll_cross_ns_) * 1e-9 <= window_s &&
          h != PushHeight::kUnknown && roll_left * est.coronal_dir > 0) {
        roll_decided_ = true;
        // A shove on one leg from the front or behind rolls the torso as fast as a push at the
        // side, and pitches it as fast too (StepSettings::answer_side_pitch_share).
        const double pitch = std::isfinite(est.pitch_rate_radps) ? est.pitch_rate_radps : 0.0;
        const bool high = h == PushHeight::kHigh;
        if (std::abs(pitch) <= cfg_.step.answer_side_pitch_share * std::abs(roll_left))
          answer_due = steps_.side_answer(high ? CoronalGroup::kShoulder : CoronalGroup::kKnee,
                                          StepTable::push_side(est.coronal_dir, high),
                                          roll_rise_s_);
        decision_ = {true, answer_due != nullptr, roll_rise_s_};
      }
    }
    if (onset_seen_ && static_cast<double>(t_ns - onset_ns_) * 1e-9 > window_s)
      onset_seen_ = false;
  }
  sig.answer = answer_due != nullptr && !sig.step;
  if (step_busy) sig.push = sig.rising = sig.release = false;
  if (answer_ != nullptr) {
    sig.placed = answer_event_ == 1;
    sig.played = answer_event_ == 2;
  }
  answer_event_ = 0;

  sm_.step(sig, t_ns, out);
  const BalanceState state = sm_.state();
  if (out.transition && out.reason == TransitionReason::kHardPush) {
    answer_ = answer_due;
    answer_t_s_ = 0;
    answer_part_ = 0;
    answer_from_ = limiter_.command();
  }
  if (state == BalanceState::kSafe) {
    if (step_) step_->reset();
    answer_ = nullptr;
    after_step_ = false;
  }
  // After a step the estimator's tilt can stay beyond its fall bound for a while (the lunge's
  // motion); its fall flag counts again once it clears, or step_grace_s after standing. And the
  // currents are read against a standing baseline learned where the robot stood before: at rest
  // in the new stance they read 1-2.6 N·m of "push" against it, which the law would counter,
  // moving the legs and keeping the estimator from learning the new stance. So pushes count
  // again once the estimator has learned its baseline again since the step (the estimate's
  // baseline_learnings grew), or at the latest step.quiet_after_s after standing.
  if (state == BalanceState::kStanding && after_step_) {
    if (out.transition) grace_from_ns_ = t_ns;
    const double since_s = static_cast<double>(t_ns - grace_from_ns_) * 1e-9;
    const bool relearned = est.baseline_learnings > learnings_at_step_;
    if ((relearned || since_s >= cfg_.step.quiet_after_s) &&
        ((est.flags & kEstFallen) == 0 || since_s > kStepGrace_s))
      after_step_ = false;
  }
  const bool playing = answer_ != nullptr;
  const bool stepping =
      playing || (step_ && (step_->active() ||
                            (out.transition && sig.step && state == BalanceState::kStepping)));
  if (stepping)
    law_->reset();  // the step owns the legs: no table pose under way when it hands back
  else
    law_->advance(est, state, out.transition, dt_s);

  JointVec q_d;
  double speed = cfg_.limits.servo_speed_radps;
  if (stepping) {
    // The stance leg keeps the body feedback (added below); the step writes the legs after it.
    q_d = pj_.standing_rad;
    settling_ = false;
    approach_w_ = 0;
  } else if (state == BalanceState::kSafe) {
    q_d = pj_.standing_rad;
    speed = cfg_.safe.speed_radps;
    settling_ = false;
    approach_w_ = 0;
  } else if (state == BalanceState::kReturning) {
    desired(q_d);
    if (!settling_ && law_->progress() <= 0.0 &&
        limiter_.reached(approach_, cfg_.ret.at_stance_rad))
      settling_ = true;
    if (settling_) {
      q_d = pj_.standing_rad;
      speed = cfg_.ret.settle_speed_radps;
    } else {
      // The approach offset comes in as a ramp over 1/omega_out (a step would jolt the body,
      // and the estimator would read the jolt as a new push).
      approach_w_ = std::min(1.0, approach_w_ + dt_s * cfg_.damped.omega_out_radps);
      const double a = cfg_.ret.approach_rad > 0 ? approach_w_ : 0.0;
      for (int i = 0; i < pj_.nq; ++i) q_d[i] += a * (approach_[i] - pj_.standing_rad[i]);
    }
  } else {
    settling_ = false;
    approach_w_ = 0;
    if (state == BalanceState::kStanding) {
      q_d = pj_.standing_rad;
    } else {
      desired(q_d);
    }
  }
  // An answer is played open loop: no feedback on either leg (it was optimised without any).
  if (use_feedback_ && state != BalanceState::kSafe && !playing) {
    if (state == BalanceState::kStanding) feedback_.track_standing(est, dt_s);
    // On in every state but the last approach to the stance (so that approach starts from the
    // exact approach point and the stance is reached the same way every time).
    if (out.transition && (out.reason == TransitionReason::kPushDetected ||
                           out.reason == TransitionReason::kPushAgain)) {
      push_t_ns_ = t_ns, pushed_ = true;
      // The verdict holds until the robot stands again: a "new" push while holding or
      // returning is mostly the body's own rebound, whose torso motion says nothing of height.
      if (out.reason == TransitionReason::kPushDetected) push_height_.start(t_ns);
    }
    if (state == BalanceState::kStanding)
      push_height_.clear();
    else
      push_height_.observe(est, t_ns, dt_s);
    const bool boost = pushed_ &&
                       (state == BalanceState::kCountering || state == BalanceState::kHolding) &&
                       static_cast<double>(t_ns - push_t_ns_) * 1e-9 < cfg_.feedback.boost_s;
    if (!(state == BalanceState::kReturning && settling_))
      feedback_.add(pj_, est, boost, push_height_.verdict(), q_d);
  }
  if (playing) {
    if (!(out.transition && out.reason == TransitionReason::kHardPush)) answer_t_s_ += dt_s;
    JointVec dq{};
    answer_offset(*answer_, pj_.nq, answer_t_s_, dq);
    // The answer starts from the standing pose; the command at the decision (the countering
    // pose and feedback of the push's first tens of ms) fades out over the lunge's key.
    const double fade = std::max(0.0, 1.0 - answer_t_s_ / answer_->keys[0].t_s);
    for (int i = 0; i < pj_.nq; ++i)
      q_d[i] = pj_.standing_rad[i] + dq[i] + fade * (answer_from_[i] - pj_.standing_rad[i]);
    const int part = answer_part(*answer_, answer_t_s_);
    if (part != answer_part_) answer_event_ = part;  // 1 placed, 2 the landing played, 3 done
    answer_part_ = part;
    if (part == 3) {
      answer_ = nullptr;
      answer_event_ = 0;
      after_step_ = true;  // returning: the usual last approach to the stance takes over
      learnings_at_step_ = est.baseline_learnings;
    }
  } else if (stepping) {
    step_event_ = step_->update(est, sig.step, dt_s, q_d);
    if (step_event_ == StepEvent::kDone) {
      step_->release();
      after_step_ = true;
      learnings_at_step_ = est.baseline_learnings;
    }
  }
  limiter_.step(q_d, dt_s, speed);

  out.t_ns = t_ns;
  out.progress = law_->progress();
  out.push_height = push_height_.verdict();
  out.n_joints = static_cast<uint16_t>(pj_.nq);
  out.q_target_rad = limiter_.command();
}

}  // namespace poise::policy
