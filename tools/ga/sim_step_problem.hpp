#pragma once
// One answer of the step table (policy/balance/step_table.hpp) as a Problem: the simulated
// TigerBot stands and is pushed from the front or from behind (or at the side of the shoulder or
// the knee), and once the policy's step rule would decide (the pitch rate towards the fall beyond
// trigger_radps, sideways the roll rate the way such a push tips the torso, from the IMU as the
// estimator reads it, at a rise time within the answer's band) it plays the candidate answer open
// loop through the policy's own interpolation (answer_offset) and joint limiter: the lunge, the
// landing held, a recovering pose, the standing pose. Scored over several push sizes, because the
// push's size is not known when the answer starts: J = the mean over the pushes of PoseScore's
// objective (a fall in [2, 3]) plus, for a robot still up, end_weight times how far it ends from
// the standing stance (a third each for a foot off the floor, the soles' distance apart off its
// standing value by end_apart_m or more, the base's tilt off its standing tilt by end_tilt_deg or
// more), so that the optimum ends standing, both feet down, in the stance.
//
// The parameters: the lunge's and the recovering pose's absolute angles of the ten leg joints,
// then four durations (reach the lunge, hold it, reach the recovering pose, reach standing).
// Deterministic: every candidate meets the same robots (the sim config's seed) and pushes.
// Sideways the answer's group is the slot's: the policy's coronal height test, which picks it in
// the closed loop, is not simulated here.

#include <memory>
#include <string>
#include <vector>

#include "drivers/sim/base_swing.hpp"
#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_config.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimator_config.hpp"
#include "policy/balance/make_controller.hpp"
#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/step_table.hpp"
#include "tools/ga/pose_score.hpp"
#include "tools/ga/problem.hpp"
#include "tools/ga/sim_pose_problem.hpp"

namespace poise::sim {
class SimRobot;
}  // namespace poise::sim

namespace poise::ga {

struct StepTiming {
  double lo_s[4] = {0.03, 0.05, 0.1, 0.2};  // reach the lunge, hold, recover, stand: bounds
  double hi_s[4] = {0.15, 0.8, 0.8, 1.2};
};

struct StepProblemSettings {
  policy::StepSlot slot;  // which answer: a chest direction, or a side group and side
  double trigger_radps = 0.3;
  double early_radps = 0.1;
  double trigger_window_s = 0.08;  // from the push's start here (the detection is ~15 ms in)
  double rise_min_s = 0.0, rise_max_s = 1.0;  // the answer's band of rise times
  double after_s = 3.5;  // the run ends this long after the push's start. Unit: [s]
  double end_weight = 0.8;
  double end_apart_m = 0.01;  // the campaign's stance test: soles' distance apart within 1 cm
  double end_tilt_deg = 1.0;  // ... and its return test: the base's tilt back within 1 degree
  // The swing back past upright: the largest tilt of the base against the first swing's
  // direction, over the larger of swing_min_deg and swing_fraction of the first swing (the
  // campaign's test for a second swing), scores up to swing_weight worse; a robot up with a
  // second swing is not in the stance.
  double swing_weight = 0.0;
  double swing_fraction = 0.2;
  double swing_min_deg = 1.0;
  // Closed loop: the candidate is played by poise itself (the policy's PoseController with a
  // table holding the candidate alone, its step on, its capture step off), driven by the push
  // estimator on the simulated sensors, as in the campaign's trial: the countering pose and body
  // feedback before the decision, the decision's own push-height tests and timing. Open loop
  // (false): the robot stands still until the rule above decides on the simulated gyro.
  bool closed_loop = false;
  PoseScoreConfig score;
  StepTiming timing;
  // The optimiser's first candidate's lunge (absolute angles of the joints, in order; empty: the
  // standing pose), e.g. a pose `poise-ga poses` found for one push size.
  std::vector<double> lunge_start;
  // Or a whole first candidate (an answer found before, in x's form; empty: from lunge_start).
  std::vector<double> x_start;
};

struct StepOutcome {
  double objective = 0.0;
  int fallen = 0, triggered = 0, stance_at_end = 0;  // of the pushes
  double decision_ms_max = 0.0;
  int second_swings = 0;
};

class SimStepProblem final : public Problem {
 public:
  SimStepProblem(sim::SimConfig config, std::vector<sim::PushSpec> pushes,
                 std::vector<PoseJoint> joints, StepProblemSettings s,
                 const est::EstimatorConfig& est, const policy::PolicyJoints& pj,
                 const policy::PolicyConfig& policy, std::size_t threads);

  std::string name() const override { return "step answer"; }
  std::size_t dimension() const override { return 2 * joints_.size() + 4; }
  const Eigen::VectorXd& lower() const override { return lower_; }
  const Eigen::VectorXd& upper() const override { return upper_; }
  double evaluate(std::span<const double> x, std::uint64_t eval_id,
                  std::size_t worker) const override;
  // The lunge_start (or standing), the standing pose to recover through, the middle times.
  std::vector<double> initial_guess() const override;

  // The answer that x stands for, in the policy's form.
  policy::StepAnswer answer(std::span<const double> x) const;
  // The x that stands for a four-key answer (the inverse of answer(), clamped to the bounds).
  std::vector<double> parameters(const policy::StepAnswer& a) const;
  StepOutcome simulate(std::span<const double> x) const;
  // One push with answer a: objective, and whether fallen / triggered / in the stance at the end.
  struct One {
    double objective = 0;
    bool fallen = false, triggered = false, stance = false;
    double decision_ms = -1;
    double rise_ms = -1;  // the rise time at the trigger (-1: never crossed it)
    double first_swing_deg = 0, second_swing_deg = 0;
    double end_tilt_deg = 0;  // the base's tilt at the end against its tilt before the push
    bool second_swing = false;
  };
  One run(const policy::StepAnswer& a, const sim::PushSpec& push) const;
  // The same with the answer the table picks for the push's rise time (the policy's choice).
  One run_table(const policy::StepTable& t, const sim::PushSpec& push) const;

 private:
  One run_impl(const policy::StepTable* t, const policy::StepAnswer* a,
               const sim::PushSpec& push) const;
  One run_closed(const policy::StepTable& t, const sim::PushSpec& push) const;
  // This thread's simulated robot, settled and standing, its push not yet scheduled.
  sim::SimRobot& settled_robot() const;
  // The score's end terms (stance, second swing) onto out.
  void finish(const PoseScore& score, const sim::BaseSwing& swing, bool feet_down, double apart_err_m,
              One& out) const;
  sim::SimConfig config_;
  std::vector<sim::PushSpec> pushes_;
  std::vector<PoseJoint> joints_;
  StepProblemSettings s_;
  int pitch_axis_ = 1, roll_axis_ = 0;
  double pitch_sign_ = 1.0, roll_sign_ = 1.0;
  std::array<double, 9> R_IS_{};
  est::EstimatorConfig est_;
  std::shared_ptr<const model::RobotModel> model_;
  std::shared_ptr<const policy::PolicySetup> setup_;  // closed loop: the policy poise runs
  policy::PolicyJoints pj_;
  policy::LimitSettings limits_;
  std::string foot_link_[2];
  Eigen::VectorXd lower_, upper_;
  std::size_t threads_ = 1;
  std::uint64_t id_ = 0;  // names this problem's robots in the threads' caches
};

}  // namespace poise::ga
