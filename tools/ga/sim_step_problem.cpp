#include "tools/ga/sim_step_problem.hpp"

#include <mujoco/mujoco.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "drivers/io/sensor_frame.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "estimators/model/robot_model.hpp"
#include "policy/balance/joint_limiter.hpp"

namespace poise::ga {

SimStepProblem::SimStepProblem(sim::SimConfig config, std::vector<sim::PushSpec> pushes,
                               std::vector<PoseJoint> joints, StepProblemSettings s,
                               const est::EstimatorConfig& est, const policy::PolicyJoints& pj,
                               const policy::PolicyConfig& policy, std::size_t threads)
    : config_(std::move(config)),
      pushes_(std::move(pushes)),
      joints_(std::move(joints)),
      s_(s),
      pitch_axis_(est.pitch_axis),
      roll_axis_(est.roll_axis),
      pitch_sign_(est.pitch_sign),
      roll_sign_(est.roll_sign),
      R_IS_(est.R_IS),
      pj_(pj),
      limits_(policy.limits),
      threads_(std::max<std::size_t>(1, threads)) {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id++;
  if (joints_.empty() || pushes_.empty())
    throw std::invalid_argument("SimStepProblem: no joints or no pushes");
  if (!(s_.after_s > s_.score.window_s))
    throw std::invalid_argument("SimStepProblem: need after_s > window_s");
  const model::RobotModel robot = model::load_robot_model(config_.robot.file);
  for (int leg = 0; leg < 2; ++leg) foot_link_[leg] = robot.legs[leg].foot_link;
  const auto n = static_cast<Eigen::Index>(joints_.size());
  lower_.resize(2 * n + 4);
  upper_.resize(2 * n + 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const PoseJoint& j = joints_[static_cast<std::size_t>(i)];
    lower_(i) = lower_(n + i) = j.lower_rad;
    upper_(i) = upper_(n + i) = j.upper_rad;
  }
  for (int k = 0; k < 4; ++k)
    lower_(2 * n + k) = s_.timing.lo_s[k], upper_(2 * n + k) = s_.timing.hi_s[k];
}

std::vector<double> SimStepProblem::initial_guess() const {
  std::vector<double> x;
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < joints_.size(); ++i)
      x.push_back(pass == 0 && !s_.lunge_start.empty()
                      ? std::clamp(s_.lunge_start[i], joints_[i].lower_rad, joints_[i].upper_rad)
                      : config_.robot.standing_q_rad[static_cast<std::size_t>(joints_[i].index)]);
  for (int k = 0; k < 4; ++k) x.push_back(0.5 * (s_.timing.lo_s[k] + s_.timing.hi_s[k]));
  return x;
}

policy::StepAnswer SimStepProblem::answer(std::span<const double> x) const {
  const std::size_t n = joints_.size();
  policy::StepAnswer a;
  a.present = true;
  a.rise_min_s = s_.rise_min_s;
  a.rise_max_s = s_.rise_max_s;
  a.n_keys = 4;
  std::vector<double> q(config_.robot.standing_q_rad.size());
  const std::vector<double>& q0 = config_.robot.standing_q_rad;
  for (int pose = 0; pose < 2; ++pose) {
    pose_target(joints_, x.subspan(pose * n, n), q0, q);
    policy::JointVec dq{};
    for (int i = 0; i < pj_.nq; ++i)
      dq[i] = q[static_cast<std::size_t>(i)] - q0[static_cast<std::size_t>(i)];
    if (pose == 0)
      a.keys[0].dq_rad = a.keys[1].dq_rad = dq;
    else
      a.keys[2].dq_rad = dq;
  }
  double t = 0;
  for (int k = 0; k < 4; ++k) {
    t += std::clamp(x[2 * n + k], s_.timing.lo_s[k], s_.timing.hi_s[k]);
    a.keys[k].t_s = t;
  }
  return a;
}

SimStepProblem::One SimStepProblem::run(const policy::StepAnswer& a,
                                        const sim::PushSpec& push) const {
  return run_impl(nullptr, &a, push);
}

SimStepProblem::One SimStepProblem::run_table(const policy::StepTable& t,
                                              const sim::PushSpec& push) const {
  return run_impl(&t, nullptr, push);
}

SimStepProblem::One SimStepProblem::run_impl(const policy::StepTable* table,
                                             const policy::StepAnswer* fixed,
                                             const sim::PushSpec& push) const {
  const policy::StepAnswer* a = nullptr;  // the answer being played
  // One robot a thread, reset to the settled standing robot for each run: the same robot as a
  // fresh one (SimRobot::reset), without building the model and settling again.
  thread_local std::unique_ptr<sim::SimRobot> cached;
  thread_local std::uint64_t owner = 0;
  if (!cached || owner != id_) {
    cached = std::make_unique<sim::SimRobot>(config_);
    owner = id_;
  } else {
    cached->reset(config_.seed);
  }
  sim::SimRobot& robot = *cached;
  robot.schedule_push(push);
  const double t_push = push.t_s;
  const double t_end = t_push + s_.after_s;
  PoseScore score(s_.score, t_push, t_end);
  const mjModel* mm = robot.model();
  const int foot[2] = {mj_name2id(mm, mjOBJ_BODY, foot_link_[0].c_str()),
                       mj_name2id(mm, mjOBJ_BODY, foot_link_[1].c_str())};
  auto apart = [&] {
    const double* p = robot.data()->xpos + 3 * foot[0];
    const double* q = robot.data()->xpos + 3 * foot[1];
    return std::hypot(p[0] - q[0], p[1] - q[1]);
  };
  auto feet_down = [&] {
    unsigned on = 0;
    const mjData* d = robot.data();
    for (int i = 0; i < d->ncon; ++i) {
      const int b1 = mm->geom_bodyid[d->contact[i].geom1],
                b2 = mm->geom_bodyid[d->contact[i].geom2];
      for (int leg = 0; leg < 2; ++leg)
        if ((b1 == foot[leg] || b2 == foot[leg]) && (b1 == 0 || b2 == 0)) on |= 1u << leg;
    }
    return on == 3u;
  };

  policy::JointLimiter limiter;
  limiter.init(pj_, limits_);
  const std::vector<double>& q0 = robot.standing_q_rad();
  policy::JointVec stand{};
  for (int i = 0; i < pj_.nq; ++i) stand[i] = q0[static_cast<std::size_t>(i)];
  limiter.reset(stand);
  const std::vector<int>& sensed = config_.robot.channel_joint;
  // The rate the rule watches, signed so that the push's tip is positive: the pitch rate towards
  // the fall; sideways the roll rate towards the robot's left (coronal_dir's sense) times the
  // way the push tips the torso (StepTable::push_side: a high push away from its side, a low one
  // towards it).
  const policy::StepSlot& slot = s_.slot;
  const bool from_left = slot.from == policy::CoronalSide::kFromLeft;
  const double tip = !slot.side ? (slot.dir == policy::StepDir::kFront ? -1.0 : 1.0)
                     : (from_left != (slot.group == policy::CoronalGroup::kShoulder)) ? 1.0
                                                                                      : -1.0;
  const int axis = slot.side ? roll_axis_ : pitch_axis_;
  // The estimator's roll rate is about +x (it tips the top to the right); towards the left is -it.
  const double axis_sign = slot.side ? -roll_sign_ : pitch_sign_;

  SensorFrame frame;
  JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(robot.n_joints());
  One out;
  double apart0 = 0, bias = 0;
  int n_bias = 0;
  double t_decide = -1, t_below = 0;
  bool crossed = false;
  constexpr double kDt_s = 1e-3;  // the controller's 1 kHz
  const auto cycles = static_cast<int64_t>(std::llround(t_end * 1e3));
  for (int64_t k = 0; k <= cycles; ++k) {
    const int64_t t_ns = k * 1'000'000;
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    robot.read(t_ns, frame);
    if (robot.fault().active) {
      out.objective = 3.0;
      out.fallen = true;
      return out;
    }
    double current_A = 0.0;
    for (const int j : sensed) current_A += robot.joint_supply_A(j);
    const bool fallen = robot.ground_truth().fallen;
    score.add(t_s, frame.imu.gyro_radps[0], frame.imu.gyro_radps[1], current_A, fallen);
    if (fallen) break;
    // The rate as the estimator reads it (push_estimator.cpp): the link frame, the configured
    // axis and sign, the bias learned standing.
    double g = 0;
    for (int c = 0; c < 3; ++c) g += R_IS_[3 * axis + c] * frame.imu.gyro_radps[c];
    if (t_s < t_push) {
      apart0 = apart();
      if (t_s > t_push - 0.3) bias += g, ++n_bias;
    }
    const double rate = axis_sign * (g - (n_bias > 0 ? bias / n_bias : 0.0));
    // The policy's rule (pose_controller.cpp): decided once, at the crossing, by the rise time.
    if (!crossed && std::abs(rate) < s_.early_radps) t_below = t_s;
    if (!crossed && t_s >= t_push && t_s < t_push + s_.trigger_window_s &&
        rate * tip >= s_.trigger_radps) {
      crossed = true;
      const double rise_s = t_s - t_below;
      out.rise_ms = rise_s * 1e3;
      a = table ? slot.answer(*table, rise_s)
          : (rise_s >= fixed->rise_min_s && rise_s < fixed->rise_max_s) ? fixed
                                                                        : nullptr;
      if (a) t_decide = t_s;
    }
    policy::JointVec q_d = stand;
    if (t_decide >= 0) {
      policy::JointVec dq{};
      policy::answer_offset(*a, pj_.nq, t_s - t_decide, dq);
      for (int i = 0; i < pj_.nq; ++i) q_d[i] += dq[i];
    }
    limiter.step(q_d, kDt_s, limits_.servo_speed_radps);
    cmd.t_ns = t_ns;
    for (int i = 0; i < pj_.nq; ++i) cmd.q_rad[static_cast<std::size_t>(i)] = limiter.command()[i];
    robot.write(t_ns, cmd);
  }
  out.fallen = score.fallen();
  out.triggered = t_decide >= 0;
  out.decision_ms = t_decide >= 0 ? (t_decide - t_push) * 1e3 : -1;
  out.objective = score.objective();
  if (!out.fallen) {
    const bool down = feet_down();
    const double err = std::abs(apart() - apart0);
    out.stance = down && err < s_.end_apart_m;
    const double e = 0.5 * (down ? 0.0 : 1.0) + 0.5 * std::min(1.0, err / (2.0 * s_.end_apart_m));
    out.objective += s_.end_weight * e;
  }
  return out;
}

StepOutcome SimStepProblem::simulate(std::span<const double> x) const {
  const policy::StepAnswer a = answer(x);
  std::vector<One> r(pushes_.size());
  tbb::task_arena arena(static_cast<int>(threads_));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, pushes_.size(),
                      [&](std::size_t i) { r[i] = run(a, pushes_[i]); });
  });
  StepOutcome o;
  for (const One& one : r) {
    o.objective += one.objective / static_cast<double>(r.size());
    o.fallen += one.fallen;
    o.triggered += one.triggered;
    o.stance_at_end += one.stance;
    o.decision_ms_max = std::max(o.decision_ms_max, one.decision_ms);
  }
  return o;
}

double SimStepProblem::evaluate(std::span<const double> x, std::uint64_t /*eval_id*/,
                                std::size_t /*worker*/) const {
  return simulate(x).objective;
}

}  // namespace poise::ga
