#include "tools/ga/sim_pose_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "drivers/io/sensor_frame.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace poise::ga {

SimPoseProblem::SimPoseProblem(sim::SimConfig config, sim::PushSpec push,
                               std::vector<PoseJoint> joints, PoseTimeline timeline,
                               PoseScoreConfig score)
    : config_(std::move(config)),
      push_(std::move(push)),
      joints_(std::move(joints)),
      timeline_(timeline),
      score_(score) {
  if (joints_.empty()) throw std::invalid_argument("SimPoseProblem: no joints to optimise");
  if (!(timeline_.react_s >= 0.0 && timeline_.ramp_s > 0.0 &&
        timeline_.hold_s > timeline_.react_s + timeline_.ramp_s &&
        timeline_.hold_s > score_.window_s)) {
    throw std::invalid_argument("SimPoseProblem: need hold_s > react_s + ramp_s and > window_s");
  }
  const auto n = static_cast<Eigen::Index>(joints_.size());
  lower_.resize(n);
  upper_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    lower_(i) = joints_[static_cast<std::size_t>(i)].lower_rad;
    upper_(i) = joints_[static_cast<std::size_t>(i)].upper_rad;
  }
}

void pose_target(std::span<const PoseJoint> joints, std::span<const double> x,
                 std::span<const double> q_stand, std::span<double> q_target) {
  std::copy(q_stand.begin(), q_stand.end(), q_target.begin());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const auto j = static_cast<std::size_t>(joints[i].index);
    q_target[j] = std::clamp(x[i], joints[i].lower_rad, joints[i].upper_rad);
    if (joints[i].mirror_index >= 0) {
      const auto m = static_cast<std::size_t>(joints[i].mirror_index);
      q_target[m] = q_stand[m] + joints[i].mirror_sign * (q_target[j] - q_stand[j]);
    }
  }
}

std::vector<double> SimPoseProblem::standing() const {
  std::vector<double> q;
  for (const PoseJoint& j : joints_) {
    q.push_back(config_.robot.standing_q_rad[static_cast<std::size_t>(j.index)]);
  }
  return q;
}

double SimPoseProblem::evaluate(std::span<const double> x, std::uint64_t /*eval_id*/,
                                std::size_t /*worker*/) const {
  return simulate(x).objective;
}

PoseOutcome SimPoseProblem::simulate(std::span<const double> x) const {
  sim::SimRobot robot(config_);
  robot.schedule_push(push_);
  const double t_push = push_.t_s;
  const double t_end = t_push + timeline_.hold_s;
  PoseScore score(score_, t_push, t_end);

  const int n_joints = robot.n_joints();
  const std::vector<double>& q_stand = robot.standing_q_rad();
  std::vector<double> q_target(q_stand.size());
  pose_target(joints_, x, q_stand, q_target);
  const std::vector<int>& sensed = config_.robot.channel_joint;

  SensorFrame frame;
  JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(n_joints);
  PoseOutcome out;
  constexpr int64_t kCycle_ns = 1'000'000;  // the controller's 1 kHz
  const auto cycles = static_cast<int64_t>(std::llround(t_end * 1e3));
  for (int64_t k = 0; k <= cycles; ++k) {
    const int64_t t_ns = k * kCycle_ns;
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    robot.read(t_ns, frame);
    if (robot.fault().active) {
      out.sim_fault = true;
      out.fallen = true;
      out.objective = 3.0;
      out.max_tilt_deg = robot.ground_truth().max_tilt_deg;
      return out;
    }
    double current_A = 0.0;
    for (const int j : sensed) current_A += robot.joint_supply_A(j);
    const bool fallen = robot.ground_truth().fallen;
    score.add(t_s, frame.imu.gyro_radps[0], frame.imu.gyro_radps[1], current_A, fallen);
    if (fallen) break;  // the objective is fixed once fallen (PoseScore)

    const double a = std::clamp((t_s - t_push - timeline_.react_s) / timeline_.ramp_s, 0.0, 1.0);
    cmd.t_ns = t_ns;
    for (int j = 0; j < n_joints; ++j) {
      const auto u = static_cast<std::size_t>(j);
      cmd.q_rad[u] = q_stand[u] + a * (q_target[u] - q_stand[u]);
    }
    robot.write(t_ns, cmd);
  }
  out.objective = score.objective();
  out.fallen = score.fallen();
  out.gyro_rms_radps = score.gyro_rms_radps();
  out.mean_current_A = score.mean_current_A();
  out.max_tilt_deg = robot.ground_truth().max_tilt_deg;
  return out;
}

}  // namespace poise::ga
