#pragma once
// The pose-table controller (poise's and the thesis's): a response law drives the state
// machine and each plane's progress; the target is the standing pose plus each engaged
// plane's table offset scaled by its progress (sagittal and coronal compose by addition);
// the joint limiter bounds it by servo speed and joint limits. On the way back every joint
// makes its last approach to the stance from the same side (ReturnSettings), so that servo
// backlash leaves the robot in the same standing pose every time. On an unsafe estimate the
// safe stance is the standing pose, approached at the safe speed. poise (not the thesis's law)
// adds its body feedback (body_feedback.hpp) to the pose from the push's detection until the
// last approach to the stance. With a robot model and step.enabled, poise also takes a capture step
// (capture_step.hpp) when the capture point leaves what the stance can hold: the step owns the
// legs from the decision to the return's end (stepping, landing, returning), then the usual last
// approach brings the command to the stance. With a step table (step_table.hpp) and step.enabled,
// a hard chest push, or one at the side of the shoulder or the knee, that the table answers is
// met by playing its answer open loop (stepping, landing, returning), the capture step then
// only for falls without an answer (step.capture).

#include <memory>

#include "policy/balance/balance_state_machine.hpp"
#include "policy/balance/body_feedback.hpp"
#include "policy/balance/capture_step.hpp"
#include "policy/balance/joint_limiter.hpp"
#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/policy_stage.hpp"
#include "policy/balance/pose_table.hpp"
#include "policy/balance/push_height.hpp"
#include "policy/balance/response_law.hpp"
#include "policy/balance/step_table.hpp"

namespace poise::policy {

class PoseController final : public PolicyStage {
 public:
  // Not RT. The controller keeps copies of pj, table and cfg.
  // robot: the model the capture step plans with (nullptr: no capture step). steps: the answers
  // to play (nullptr: none); both only with step.enabled, and never with the thesis's law.
  PoseController(const PolicyJoints& pj, const PoseTable& table, const PolicyConfig& cfg,
                 bool thesis_law, const model::RobotModel* robot = nullptr,
                 const StepTable* steps = nullptr);
  void step(const Estimate& est, const SensorFrame& in, int64_t t_ns, PolicyOutput& out) override;

  const ResponseLaw& law() const { return *law_; }
  const JointLimiter& limiter() const { return limiter_; }
  // The standing command (stance_command; the robot's standing pose under the thesis's law).
  const JointVec& stance() const { return pj_.standing_rad; }
  bool settling() const { return settling_; }
  const JointVec& approach_point() const { return approach_; }
  const CaptureStep* capture_step() const { return step_.get(); }
  // For diagnostics that give the step a state of their own (CaptureStep::set_truth).
  CaptureStep* capture_step() { return step_.get(); }
  // The step-table answer being played (nullptr: none) and how long it has played.
  const StepAnswer* playing() const { return answer_; }
  double playing_s() const { return answer_t_s_; }
  // The last push's step-table decision (diagnostics: the optimiser's closed-loop check prints
  // it): decided once a push, in the plane whose rate crossed first, by the rise time to that
  // crossing, whether or not an answer's band held it. rise_s < 0: no decision yet.
  struct Decision {
    bool coronal = false;   // decided on the roll rate (a side answer), else on the pitch rate
    bool answered = false;  // an answer's band held the rise (it may still be refused a start)
    double rise_s = -1;     // Unit: [s]
  };
  const Decision& last_decision() const { return decision_; }

 private:
  void desired(JointVec& q_d) const;
  PolicyJoints pj_;
  PoseTable table_;
  PolicyConfig cfg_;
  std::unique_ptr<ResponseLaw> law_;
  BalanceStateMachine sm_;
  JointLimiter limiter_;
  BodyFeedback feedback_;
  PushHeightTest push_height_;  // high or low: the feedback's ankle damping depends on it
  std::unique_ptr<CaptureStep> step_;
  StepEvent step_event_ = StepEvent::kNone;  // last cycle's, for this cycle's machine
  StepTable steps_;
  bool have_steps_ = false;
  const StepAnswer* answer_ = nullptr;  // into steps_: the answer being played
  double answer_t_s_ = 0;               // since its decision
  int answer_part_ = 0;                 // answer_part() at the last cycle
  JointVec answer_from_{};              // the command at its decision
  PushHeightTest answer_height_{0.01};  // (its window set in the constructor) started at the estimator's onset (the answer's own verdict)
  bool onset_seen_ = false;       // an onset within trigger_window_s
  bool decided_ = false;          // this push's answer was decided (or found none)
  bool crossed_ = false;          // |pitch rate| reached trigger_radps since last below early_radps
  int64_t onset_ns_ = 0, cross_ns_ = 0;
  int64_t below_ns_ = 0;  // the last cycle the pitch rate was below the table's early_radps
  double cross_rise_s_ = 0;
  // The same for a push from the side, on the roll rate (its own decision, once a push): the
  // coronal height test picks the side group (high: side_shoulder, low: side_knee).
  bool have_side_ = false;
  PushHeightTest roll_height_{0.01, HeightPlane::kCoronal};  // (window set in the constructor)
  bool roll_decided_ = false, roll_crossed_ = false;
  int64_t roll_cross_ns_ = 0, roll_below_ns_ = 0;
  double roll_rise_s_ = 0;
  Decision decision_;
  int64_t grace_from_ns_ = 0;  // standing again after a step: when
  static constexpr double kStepGrace_s = 1.0;
  int answer_event_ = 0;  // last cycle's: 1 the lunge reached, 2 the landing key reached
  bool after_step_ = false;  // the step is done; the last approach to the stance is under way
  uint32_t learnings_at_step_ = 0;  // the estimate's baseline_learnings when the step was done
  bool use_feedback_ = false;
  JointVec approach_{};  // standing + side * approach_rad: where the last approach starts
  bool started_ = false;
  bool settling_ = false;  // returning: past the approach point, closing in on the stance
  double approach_w_ = 0;  // returning: how much of the approach offset is in (ramps 0 -> 1)
  bool pushed_ = false;    // a push was detected (push_t_ns_ is valid)
  int64_t push_t_ns_ = 0;  // when: the feedback's push boost runs from here
  int64_t last_t_ns_ = 0;
  int valid_cycles_ = 0;
};

}  // namespace poise::policy
