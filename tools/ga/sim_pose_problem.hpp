#pragma once
// One cell of the pose table as a Problem: the simulated TigerBot (drivers/sim) stands, is
// pushed, and from `react_s` after the push's start moves linearly, over `ramp_s`, from its
// standing pose into the candidate pose, which it holds until `hold_s` after the push; the
// PoseScore of that run is the objective. The parameters are absolute angles of the chosen leg
// joints (docs/method.md §11: the ten leg joints; the hip yaws and the waist stay at standing).
//
// The objective is deterministic: every candidate meets the same robot (the sim config's seed)
// and the same push, so eval_id is not used. Each evaluation builds its own SimRobot (it has
// no reset), so evaluations on different workers share nothing.

#include <string>
#include <vector>

#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_config.hpp"
#include "tools/ga/pose_score.hpp"
#include "tools/ga/problem.hpp"

namespace poise::ga {

struct PoseJoint {
  std::string name;
  int index = 0;  // in the robot description's joint order
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  // mirror_legs: the other leg's twin (r_* for l_*), which follows this joint mirrored through
  // the sagittal plane: twin = its standing + mirror_sign * (this - this joint's standing), with
  // mirror_sign -1 for roll and yaw joints. -1: no twin.
  int mirror_index = -1;
  double mirror_sign = 1.0;
};

// The whole robot's target for parameters x (absolute angles of joints, clamped into their
// bounds; twins mirrored; every other joint at q_stand). Allocates nothing: q_target has n joints.
void pose_target(std::span<const PoseJoint> joints, std::span<const double> x,
                 std::span<const double> q_stand, std::span<double> q_target);

struct PoseTimeline {
  double react_s = 0.03;  // from the push's start to the first move (detection). Unit: [s]
  double ramp_s = 0.3;    // standing -> candidate, linear. Unit: [s]
  double hold_s = 2.0;    // the run ends this long after the push's start. Unit: [s]
};

// What one run did, for the pose table's report.
struct PoseOutcome {
  double objective = 0.0;
  bool fallen = false;
  bool sim_fault = false;  // the physics blew up (objective 3, as a fall at once)
  double gyro_rms_radps = 0.0;
  double mean_current_A = 0.0;
  double max_tilt_deg = 0.0;
};

class SimPoseProblem final : public Problem {
 public:
  SimPoseProblem(sim::SimConfig config, sim::PushSpec push, std::vector<PoseJoint> joints,
                 PoseTimeline timeline, PoseScoreConfig score);

  std::string name() const override { return "pose " + push_.text; }
  std::size_t dimension() const override { return joints_.size(); }
  const Eigen::VectorXd& lower() const override { return lower_; }
  const Eigen::VectorXd& upper() const override { return upper_; }
  double evaluate(std::span<const double> x, std::uint64_t eval_id,
                  std::size_t worker) const override;

  // The standing pose: hold still and take the push.
  std::vector<double> initial_guess() const override { return standing(); }

  // Runs the push with pose x (absolute angles of joints(), in order).
  PoseOutcome simulate(std::span<const double> x) const;
  // The standing pose's angles of joints() (the baseline: hold still and take the push).
  std::vector<double> standing() const;
  const std::vector<PoseJoint>& joints() const { return joints_; }

 private:
  sim::SimConfig config_;
  sim::PushSpec push_;
  std::vector<PoseJoint> joints_;
  PoseTimeline timeline_;
  PoseScoreConfig score_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace poise::ga
