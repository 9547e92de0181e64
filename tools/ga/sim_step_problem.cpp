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
#include "estimators/push/push_estimator.hpp"
#include "policy/balance/joint_limiter.hpp"
#include "policy/balance/pose_controller.hpp"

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
      est_(est),
      pj_(pj),
      limits_(policy.limits),
      threads_(std::max<std::size_t>(1, threads)) {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id++;
  if (joints_.empty() || pushes_.empty())
    throw std::invalid_argument("SimStepProblem: no joints or no pushes");
  if (!(s_.after_s > s_.score.window_s))
    throw std::invalid_argument("SimStepProblem: need after_s > window_s");
  model_ = std::make_shared<const model::RobotModel>(model::load_robot_model(config_.robot.file));
  const model::RobotModel& robot = *model_;
  for (int leg = 0; leg < 2; ++leg) foot_link_[leg] = robot.legs[leg].foot_link;
  if (s_.closed_loop) {
    auto setup = std::make_shared<policy::PolicySetup>(policy::load_policy_setup(policy.path));
    setup->cfg = policy;  // the settings given (a caller may have changed some)
    setup->cfg.step.enabled = true;
    setup->cfg.step.capture = false;
    setup_ = std::move(setup);
  }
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
  if (!s_.x_start.empty()) return s_.x_start;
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

std::vector<double> SimStepProblem::parameters(const policy::StepAnswer& a) const {
  if (a.n_keys != 4) throw std::invalid_argument("SimStepProblem: an answer of 4 keys only");
  std::vector<double> x;
  const std::vector<double>& q0 = config_.robot.standing_q_rad;
  for (const int key : {0, 2})
    for (const PoseJoint& j : joints_)
      x.push_back(std::clamp(q0[static_cast<std::size_t>(j.index)] +
                                 a.keys[key].dq_rad[static_cast<std::size_t>(j.index)],
                             j.lower_rad, j.upper_rad));
  double t = 0;
  for (int k = 0; k < 4; ++k) {
    x.push_back(std::clamp(a.keys[k].t_s - t, s_.timing.lo_s[k], s_.timing.hi_s[k]));
    t = a.keys[k].t_s;
  }
  return x;
}

SimStepProblem::One SimStepProblem::run(const policy::StepAnswer& a,
                                        const sim::PushSpec& push) const {
  return run_impl(nullptr, &a, push);
}

SimStepProblem::One SimStepProblem::run_table(const policy::StepTable& t,
                                              const sim::PushSpec& push) const {
  return run_impl(&t, nullptr, push);
}

namespace {

// Both feet on the floor (each foot body in contact with the world body).
bool feet_down(const mjModel* mm, const mjData* d, const int foot[2]) {
  unsigned on = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = mm->geom_bodyid[d->contact[i].geom1], b2 = mm->geom_bodyid[d->contact[i].geom2];
    for (int leg = 0; leg < 2; ++leg)
      if ((b1 == foot[leg] || b2 == foot[leg]) && (b1 == 0 || b2 == 0)) on |= 1u << leg;
  }
  return on == 3u;
}

// The soles' distance apart on the floor plane (the campaign's stance test). Unit: [m]
double soles_apart_m(const mjData* d, const int foot[2]) {
  const double* p = d->xpos + 3 * foot[0];
  const double* q = d->xpos + 3 * foot[1];
  return std::hypot(p[0] - q[0], p[1] - q[1]);
}

// One cycle's sensing, as both runs read it: the frame, and the score's sample of the gyro and
// the sensed joints' summed supply current. kSimFault: the simulator failed (the run is lost);
// kFallen: the robot is down (the run ends).
enum class CycleRead { kGoOn, kSimFault, kFallen };
CycleRead read_cycle(sim::SimRobot& robot, int64_t t_ns, double t_s, const std::vector<int>& sensed,
                     PoseScore& score, SensorFrame& frame) {
  robot.read(t_ns, frame);
  if (robot.fault().active) return CycleRead::kSimFault;
  double current_A = 0.0;
  for (const int j : sensed) current_A += robot.joint_supply_A(j);
  const bool fallen = robot.ground_truth().fallen;
  score.add(t_s, frame.imu.gyro_radps[0], frame.imu.gyro_radps[1], current_A, fallen);
  return fallen ? CycleRead::kFallen : CycleRead::kGoOn;
}

}  // namespace

// One robot a thread, reset to the settled standing robot for each run: the same robot as a
// fresh one (SimRobot::reset), without building the model and settling again. Shared by the
// open- and the closed-loop runs, which both start from that robot.
sim::SimRobot& SimStepProblem::settled_robot() const {
  thread_local std::unique_ptr<sim::SimRobot> cached;
  thread_local std::uint64_t owner = 0;
  if (!cached || owner != id_) {
    cached = std::make_unique<sim::SimRobot>(config_);
    owner = id_;
  } else {
    cached->reset(config_.seed);
  }
  return *cached;
}

SimStepProblem::One SimStepProblem::run_impl(const policy::StepTable* table,
                                             const policy::StepAnswer* fixed,
                                             const sim::PushSpec& push) const {
  if (s_.closed_loop) {
    if (table) return run_closed(*table, push);
    policy::StepTable t;
    t.trigger_radps = s_.trigger_radps;
    t.early_radps = s_.early_radps;
    t.trigger_window_s = s_.trigger_window_s;
    s_.slot.of(t)[0] = *fixed;
    policy::mirror_side_answers(t, pj_);  // a side answer from the left: its mirror for the right
    return run_closed(t, push);
  }
  const policy::StepAnswer* a = nullptr;  // the answer being played
  sim::SimRobot& robot = settled_robot();
  robot.schedule_push(push);
  const double t_push = push.t_s;
  const double t_end = t_push + s_.after_s;
  PoseScore score(s_.score, t_push, t_end);
  const mjModel* mm = robot.model();
  const int foot[2] = {mj_name2id(mm, mjOBJ_BODY, foot_link_[0].c_str()),
                       mj_name2id(mm, mjOBJ_BODY, foot_link_[1].c_str())};
  auto apart = [&] { return soles_apart_m(robot.data(), foot); };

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
  sim::BaseSwing swing;  // the campaign's measure of the swings and the end tilt
  double apart0 = 0, bias = 0;
  int n_bias = 0;
  double t_decide = -1, t_below = 0;
  bool crossed = false;
  constexpr double kDt_s = 1e-3;  // the controller's 1 kHz
  const auto cycles = static_cast<int64_t>(std::llround(t_end * 1e3));
  for (int64_t k = 0; k <= cycles; ++k) {
    const int64_t t_ns = k * 1'000'000;
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    const CycleRead read = read_cycle(robot, t_ns, t_s, sensed, score, frame);
    if (read == CycleRead::kSimFault) {
      out.objective = 3.0;
      out.fallen = true;
      return out;
    }
    if (read == CycleRead::kFallen) break;
    swing.add(robot.data()->qpos + 3, t_s < t_push);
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
  out.triggered = t_decide >= 0;
  out.decision_ms = t_decide >= 0 ? (t_decide - t_push) * 1e3 : -1;
  finish(score, swing, feet_down(mm, robot.data(), foot), std::abs(apart() - apart0), out);
  return out;
}

void SimStepProblem::finish(const PoseScore& score, const sim::BaseSwing& swing, bool down,
                            double apart_err_m, One& out) const {
  constexpr double kDeg = 180.0 / M_PI;
  out.fallen = score.fallen();
  out.objective = score.objective();
  out.first_swing_deg = swing.peak_rad() * kDeg;
  out.second_swing_deg = swing.opposite_rad() * kDeg;
  out.end_tilt_deg = swing.tilt_rad() * kDeg;
  const double limit_deg = std::max(s_.swing_min_deg, s_.swing_fraction * out.first_swing_deg);
  out.second_swing = out.second_swing_deg > limit_deg;
  if (!out.fallen) {
    out.stance = down && apart_err_m < s_.end_apart_m && !out.second_swing &&
                 out.end_tilt_deg < s_.end_tilt_deg;
    const double e = (down ? 0.0 : 1.0) / 3.0 +
                     std::min(1.0, apart_err_m / (2.0 * s_.end_apart_m)) / 3.0 +
                     std::min(1.0, out.end_tilt_deg / (2.0 * s_.end_tilt_deg)) / 3.0;
    out.objective += s_.end_weight * e;
    out.objective += s_.swing_weight * std::min(1.0, out.second_swing_deg / limit_deg);
  }
}

SimStepProblem::One SimStepProblem::run_closed(const policy::StepTable& table,
                                               const sim::PushSpec& push) const {
  sim::SimRobot& robot = settled_robot();
  robot.schedule_push(push);
  const double t_push = push.t_s;
  const double t_end = t_push + s_.after_s;
  PoseScore score(s_.score, t_push, t_end);
  const mjModel* mm = robot.model();
  const int foot[2] = {mj_name2id(mm, mjOBJ_BODY, foot_link_[0].c_str()),
                       mj_name2id(mm, mjOBJ_BODY, foot_link_[1].c_str())};
  auto apart = [&] { return soles_apart_m(robot.data(), foot); };
  est::PushEstimator estimator;
  estimator.init(est_, model_);
  const policy::PolicySetup& ps = *setup_;
  policy::PoseController ctl(ps.joints, ps.table, ps.cfg, false, nullptr, &table);
  SensorFrame frame;
  JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(robot.n_joints());
  const std::vector<double>& q0 = robot.standing_q_rad();
  for (int j = 0; j < cmd.n_joints; ++j) cmd.q_rad[static_cast<std::size_t>(j)] = q0[static_cast<std::size_t>(j)];
  Estimate e;
  PolicyOutput pout;
  const std::vector<int>& sensed = config_.robot.channel_joint;
  sim::BaseSwing swing;  // the campaign's measure of the swings and the end tilt
  One out;
  double apart0 = 0, t_decide = -1;
  const auto push_ns = static_cast<int64_t>(std::llround(t_push * 1e9));
  const auto cycles = static_cast<int64_t>(std::llround(t_end * 1e3));
  for (int64_t k = 0; k <= cycles; ++k) {
    const int64_t t_ns = k * 1'000'000;
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    const CycleRead read = read_cycle(robot, t_ns, t_s, sensed, score, frame);
    if (read == CycleRead::kSimFault) {
      out.objective = 3.0;
      out.fallen = true;
      return out;
    }
    if (read == CycleRead::kFallen) break;
    swing.add(robot.data()->qpos + 3, t_ns < push_ns);
    if (t_ns < push_ns) apart0 = apart();
    estimator.step(frame, cmd, t_ns, e);
    ctl.step(e, frame, t_ns, pout);
    if (pout.transition && pout.reason == TransitionReason::kHardPush && t_decide < 0 &&
        t_ns >= push_ns) {
      t_decide = t_s;
    }
    cmd.t_ns = t_ns;
    for (int i = 0; i < pout.n_joints; ++i) cmd.q_rad[static_cast<std::size_t>(i)] = pout.q_target_rad[i];
    robot.write(t_ns, cmd);
  }
  out.triggered = t_decide >= 0;
  out.decision_ms = t_decide >= 0 ? (t_decide - t_push) * 1e3 : -1;
  // The policy's own rise time, also for a push no answer's band held (why it did not step).
  const policy::PoseController::Decision& d = ctl.last_decision();
  out.rise_ms = d.rise_s >= 0 ? d.rise_s * 1e3 : -1;
  finish(score, swing, feet_down(mm, robot.data(), foot), std::abs(apart() - apart0), out);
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
    o.second_swings += one.second_swing;
  }
  return o;
}

double SimStepProblem::evaluate(std::span<const double> x, std::uint64_t /*eval_id*/,
                                std::size_t /*worker*/) const {
  return simulate(x).objective;
}

}  // namespace poise::ga
