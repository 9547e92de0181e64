// The capture step (policy/balance/capture_step.hpp): the capture point from the robot model, the
// decision, the step's path by the closed-form IK (flat sole, no crossing), the return to the
// exact standing pose, the recorded transitions and no allocation.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <vector>

#include "estimators/model/kinematics.hpp"
#include "policy/balance/capture_step.hpp"
#include "policy/balance/imu_pd_controller.hpp"
#include "policy/balance/pose_controller.hpp"
#include "policy_fixture.hpp"
#include "rt/alloc_counter.hpp"

namespace poise::policy {
namespace {

using test::setup;
constexpr int64_t kMs = 1'000'000;

// The shipped settings with poise's step switched on (it ships off: docs/policy.md says why).
const PolicyConfig& step_cfg() {
  static const PolicyConfig c = [] {
    PolicyConfig k = setup().cfg;
    k.step.enabled = true;
    return k;
  }();
  return c;
}

// Standing still for 1.5 s, then a fall: backwards (pitch) or to the right (roll), at rate_radps,
// for fall_s; then quiet again (the body caught).
Estimate fall_estimate(double t_s, double pitch_rate, double roll_rate, double fall_s = 0.15) {
  Estimate e = test::quiet();
  if (t_s > 1.5 && t_s < 1.5 + fall_s) {
    const double dt = t_s - 1.5;
    e.pitch_rate_radps = pitch_rate;
    e.tilt_pitch_rad = pitch_rate * dt;
    e.roll_rate_radps = roll_rate;
    e.tilt_roll_rad = -roll_rate * dt;  // the estimator's roll is positive towards the left
  }
  return e;
}

// The sole's orientation in the ground frame for the commanded leg, with the pelvis tilted as the
// estimate says (the step keeps a flat sole against the floor, not against the pelvis).
Eigen::Matrix3d sole_in_ground(const model::RobotModel& m, const PolicyJoints& pj, int leg,
                               const JointVec& q, double pitch, double roll) {
  model::LegAngles a{};
  for (int s = 0; s < kLegSlots; ++s) a[s] = q[pj.leg[leg][s]];
  const model::Pose X = model::leg_forward(m, leg, a);
  const Eigen::Matrix3d R_GP = model::rotation_about(Eigen::Vector3d::UnitY(), pitch) *
                               model::rotation_about(Eigen::Vector3d::UnitX(), roll);
  return R_GP * X.R;
}

TEST(CaptureStep, capture_point_is_the_linear_inverted_pendulums_from_the_standing_model) {
  const auto& s = setup();
  CaptureStep cs(*s.robot, s.joints, s.cfg.step, 9.5, false);
  EXPECT_GT(cs.z_com_m(), 0.2);
  EXPECT_LT(cs.z_com_m(), 0.45);
  EXPECT_NEAR(cs.omega_radps(), std::sqrt(9.81 / cs.z_com_m()), 1e-12);
  // The support rectangle spans both soles (0.14 x 0.08 m each, 0.10 m apart).
  EXPECT_NEAR(cs.support_y_max() - cs.support_y_min(), 0.18, 1e-9);
  EXPECT_NEAR(cs.support_x_max() - cs.support_x_min(), 0.14, 1e-9);
  Estimate e = test::quiet();
  for (int i = 0; i < 1200; ++i) cs.track_standing(e, 0.001);
  EXPECT_FALSE(cs.check(e));
  // Falling backwards at 1 rad/s, tilted 0.1 rad: ξ = c + v/ω.
  e.tilt_pitch_rad = -0.1;
  e.pitch_rate_radps = -1.0;
  const bool out = cs.check(e);
  const double z = cs.z_com_m();
  const double cx = cs.last_cp().cx_m;
  EXPECT_NEAR(cs.last_cp().x_m, cx + z * std::cos(-0.1) * -1.0 / cs.omega_radps(), 1e-12);
  EXPECT_LT(cs.last_cp().x_m, cs.support_x_min());
  EXPECT_TRUE(out);
  // The push estimate moves the prediction only when the currents are used.
  e.push_active = true;
  e.sagittal_Nm = 10.0;
  e.sagittal_dir = -1;
  cs.check(e);
  const double imu_only = cs.last_cp().x_m;
  CaptureStep with_currents(*s.robot, s.joints, s.cfg.step, 9.5, true);
  for (int i = 0; i < 1200; ++i) with_currents.track_standing(test::quiet(), 0.001);
  with_currents.check(e);
  EXPECT_LT(with_currents.last_cp().x_m, imu_only - 0.01);
}

TEST(CaptureStep, a_given_truth_replaces_the_estimate_and_can_decide_at_the_push_start) {
  // poise-campaign --step-oracle / --step-oracle-onset: the simulator's state drives the step.
  const auto& s = setup();
  CaptureStep cs(*s.robot, s.joints, s.cfg.step, 9.5, true);
  Estimate e = test::quiet();
  for (int i = 0; i < 1200; ++i) cs.track_standing(e, 0.001);
  // The estimate says falling backwards; the truth says standing still: the truth wins.
  e.tilt_pitch_rad = -0.1;
  e.pitch_rate_radps = -1.0;
  e.push_active = true;
  e.sagittal_Nm = 10.0;
  e.sagittal_dir = -1;
  ASSERT_TRUE(cs.check(e));
  EXPECT_FALSE(cs.uses_truth());
  BodyTruth t;
  t.com_x_m = -0.01, t.com_y_m = 0.002;
  cs.set_truth(t);
  EXPECT_TRUE(cs.uses_truth());
  EXPECT_FALSE(cs.check(e));
  EXPECT_DOUBLE_EQ(cs.last_cp().x_m, -0.01);
  EXPECT_DOUBLE_EQ(cs.last_cp().y_m, 0.002);
  // ξ = c + v/ω from the truth alone (the push estimate adds nothing to it).
  t.com_vx_mps = -0.5;
  t.com_vy_mps = 0.1;
  cs.set_truth(t);
  const bool out = cs.check(e);
  EXPECT_NEAR(cs.last_cp().x_m, -0.01 - 0.5 / cs.omega_radps(), 1e-12);
  EXPECT_NEAR(cs.last_cp().y_m, 0.002 + 0.1 / cs.omega_radps(), 1e-12);
  EXPECT_EQ(out, cs.last_cp().beyond_m > s.cfg.step.recoverable_m);
  EXPECT_LT(cs.last_cp().x_m, cs.support_x_min());
  // step_now: a step whatever the capture point, once the standing tilt is known.
  t = BodyTruth{};
  t.step_now = true;
  cs.set_truth(t);
  EXPECT_TRUE(cs.check(test::quiet()));
  CaptureStep fresh(*s.robot, s.joints, s.cfg.step, 9.5, true);
  fresh.set_truth(t);
  EXPECT_FALSE(fresh.check(test::quiet()));  // no standing second yet
}

struct StepRun {
  std::vector<BalanceState> states;
  std::vector<TransitionReason> reasons;
  PolicyOutput last{};
  int swing_leg = -1;
  double land_x = 0, land_y = 0;
  double min_swing_sole_tilt = 1, max_lift = 0;  // cos of the placed sole's tilt; lift (m)
  double landed_x = 0;  // where the step takes the stepping sole to be after touchdown (G)
  bool landed = false;
};

template <typename Ctl>
StepRun run(Ctl& ctl, double pitch_rate, double roll_rate, double seconds = 6.0) {
  const auto& s = setup();
  StepRun r;
  SensorFrame in{};
  PolicyOutput o{};
  const model::RobotModel& m = *s.robot;
  model::LegAngles st{};
  for (int k = 0; k < kLegSlots; ++k) st[k] = s.joints.standing_rad[s.joints.leg[0][k]];
  const double z0 = model::leg_forward(m, 0, st).p.z();
  for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) {
    const double t = i * 0.001;
    const Estimate e = fall_estimate(t, pitch_rate, roll_rate);
    ctl.step(e, in, i * kMs, o);
    if (o.transition) r.states.push_back(o.state), r.reasons.push_back(o.reason);
    const CaptureStep* cs = ctl.capture_step();
    if (cs && cs->phase() == StepPhase::kSwing) {
      r.swing_leg = cs->swing_leg();
      r.land_x = cs->land_x_m(), r.land_y = cs->land_y_m();
      model::LegAngles a{};
      for (int k = 0; k < kLegSlots; ++k) a[k] = o.q_target_rad[s.joints.leg[cs->swing_leg()][k]];
      r.max_lift = std::max(r.max_lift, model::leg_forward(m, cs->swing_leg(), a).p.z() - z0);
    }
    if (cs && cs->phase() == StepPhase::kLanding && !r.landed)
      r.landed = true, r.landed_x = cs->foot_x_m(cs->swing_leg());
  }
  r.last = o;
  return r;
}

TEST(CaptureStep, poise_steps_back_records_every_transition_and_ends_in_the_exact_stance) {
  const auto& s = setup();
  PoseController ctl(s.joints, s.table, step_cfg(), false, &*s.robot);
  ASSERT_NE(ctl.capture_step(), nullptr);
  const StepRun r = run(ctl, -1.5, 0.0);
  const std::vector<BalanceState> want = {BalanceState::kStepping, BalanceState::kLanding,
                                          BalanceState::kReturning, BalanceState::kStanding};
  EXPECT_EQ(r.states, want);
  ASSERT_EQ(r.reasons.size(), 4u);
  EXPECT_EQ(r.reasons[0], TransitionReason::kCaptureOutside);
  EXPECT_EQ(r.reasons[1], TransitionReason::kFootPlaced);
  EXPECT_TRUE(r.reasons[2] == TransitionReason::kLandedStill ||
              r.reasons[2] == TransitionReason::kLandedTimeout);
  EXPECT_EQ(r.reasons[3], TransitionReason::kBackAtStance);
  // Backwards, beyond the heels, within the step's reach; the foot lifted; sole flat on the floor.
  EXPECT_LT(r.land_x, ctl.capture_step()->support_x_min());
  EXPECT_GE(r.land_x, ctl.capture_step()->sole_x_m(r.swing_leg) - s.cfg.step.max_step_m - 1e-9);
  EXPECT_GT(r.max_lift, 0.5 * s.cfg.step.lift_m);
  // After touchdown the foot is taken where the lagging servos have it: behind its standing
  // place, short of the commanded landing point (its command lagged by servo_lag_s).
  ASSERT_TRUE(r.landed);
  EXPECT_LT(r.landed_x, ctl.capture_step()->sole_x_m(r.swing_leg) - 0.01);
  EXPECT_GT(r.landed_x, r.land_x);
  EXPECT_EQ(r.last.state, BalanceState::kStanding);
  EXPECT_EQ(r.last.q_target_rad, ctl.stance());
}

TEST(CaptureStep, the_swing_keeps_the_sole_parallel_to_the_floor_within_the_joint_limits) {
  const auto& s = setup();
  CaptureStep cs(*s.robot, s.joints, s.cfg.step, 9.5, true);
  for (int i = 0; i < 1200; ++i) cs.track_standing(test::quiet(), 0.001);
  double worst_cos = 1;
  int swing_cycles = 0;
  for (int i = 0; i < 3000; ++i) {
    const Estimate e = fall_estimate(1.5 + i * 0.001, -1.5, 0.0, 0.3);
    const bool outside = cs.check(e);
    JointVec q = s.joints.standing_rad;
    cs.update(e, outside && !cs.active(), 0.001, q);
    for (int j = 0; j < s.joints.nq; ++j) {
      EXPECT_GE(q[j], s.joints.lower_rad[j] - 1e-9) << s.joints.names[j];
      EXPECT_LE(q[j], s.joints.upper_rad[j] + 1e-9) << s.joints.names[j];
    }
    if (cs.phase() != StepPhase::kSwing) continue;
    ++swing_cycles;
    const Eigen::Matrix3d R = sole_in_ground(*s.robot, s.joints, cs.swing_leg(), q,
                                             e.tilt_pitch_rad, -e.tilt_roll_rad);
    worst_cos = std::min(worst_cos, R(2, 2));
  }
  EXPECT_GT(swing_cycles, 100);
  EXPECT_GT(worst_cos, std::cos(0.01));  // a cycle whose target is out of reach holds the last solution
}

TEST(CaptureStep, the_weight_shift_moves_the_pelvis_over_the_stance_foot_before_the_lift) {
  // pre_shift_m / pre_shift_s: both feet stay down while the pelvis goes towards the stance foot.
  const auto& s = setup();
  StepSettings st = s.cfg.step;
  st.pre_shift_m = 0.03;
  st.pre_shift_s = 0.06;
  CaptureStep cs(*s.robot, s.joints, st, 9.5, false);
  for (int i = 0; i < 1200; ++i) cs.track_standing(test::quiet(), 0.001);
  BodyTruth t;  // level and still: only the shift moves the legs
  t.step_now = true;
  cs.set_truth(t);
  const auto ankle_in_pelvis = [&](int leg, const JointVec& q) {
    model::LegAngles a{};
    for (int k = 0; k < kLegSlots; ++k) a[k] = q[s.joints.leg[leg][k]];
    return model::leg_forward(*s.robot, leg, a).p;
  };
  const JointVec q0 = s.joints.standing_rad;
  const Eigen::Vector3d st0 = ankle_in_pelvis(kLegLeft, q0), sw0 = ankle_in_pelvis(kLegRight, q0);
  bool started = false;
  Eigen::Vector3d st_end = st0, sw_end = sw0;
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(cs.check(test::quiet()));
    JointVec q = s.joints.standing_rad;
    cs.update(test::quiet(), !cs.active(), 0.001, q);
    ASSERT_EQ(cs.phase(), StepPhase::kSwing);
    if (!started) {
      started = true;
      ASSERT_EQ(cs.swing_leg(), kLegLeft) << "the lighter leg (load share 0.5: left)";
    }
    const int stance = 1 - cs.swing_leg();
    const Eigen::Vector3d a_st = ankle_in_pelvis(stance, q), a_sw = ankle_in_pelvis(cs.swing_leg(), q);
    // Feet down: both ankles at the same height below the pelvis as standing, the same distance
    // apart.
    EXPECT_NEAR(a_sw.z() - a_st.z(), sw0.z() - st0.z(), 1e-6);
    EXPECT_NEAR((a_sw - a_st).norm(), (sw0 - st0).norm(), 1e-6);
    st_end = a_st, sw_end = a_sw;
  }
  // The pelvis went 3 cm towards the stance (right) foot: its ankle is 3 cm nearer under it.
  EXPECT_NEAR(st_end.y() - ankle_in_pelvis(kLegRight, q0).y(), 0.03, 1e-3);
  // Then the lift.
  double lift = 0;
  for (int i = 0; i < 100; ++i) {
    JointVec q = s.joints.standing_rad;
    cs.update(test::quiet(), false, 0.001, q);
    if (cs.phase() != StepPhase::kSwing) break;
    lift = std::max(lift, ankle_in_pelvis(kLegLeft, q).z() - ankle_in_pelvis(kLegRight, q).z());
  }
  EXPECT_GT(lift, 0.5 * st.lift_m);
}

TEST(CaptureStep, a_fall_to_the_right_steps_with_the_right_leg_outwards_without_crossing) {
  const auto& s = setup();
  ImuPdController ctl(s.joints, s.cfg, PdStrategy::kAnkle, &*s.robot);
  const StepRun r = run(ctl, 0.0, 1.5);  // roll rate about +x: the top goes right (-y)
  EXPECT_EQ(r.swing_leg, kLegRight);
  EXPECT_LT(r.land_y, ctl.capture_step()->support_y_min());
  EXPECT_LE(r.land_y, ctl.capture_step()->sole_y_m(kLegLeft) - s.cfg.step.min_width_m + 1e-9);
  ASSERT_FALSE(r.states.empty());
  // The ankle damper may counter first; the capture point then crosses recoverable_m.
  EXPECT_NE(std::find(r.states.begin(), r.states.end(), BalanceState::kStepping), r.states.end());
  EXPECT_EQ(r.last.state, BalanceState::kStanding);
  EXPECT_EQ(r.last.q_target_rad, s.joints.standing_rad);
}

TEST(CaptureStep, a_sway_the_stance_holds_takes_no_step) {
  const auto& s = setup();
  PoseController ctl(s.joints, s.table, step_cfg(), false, &*s.robot);
  const StepRun r = run(ctl, -0.1, 0.05, 3.0);
  for (BalanceState st : r.states) EXPECT_NE(st, BalanceState::kStepping);
}

TEST(CaptureStep, the_whole_step_allocates_nothing) {
  ASSERT_TRUE(rt::alloc_counting_active());
  const auto& s = setup();
  PoseController poise_ctl(s.joints, s.table, step_cfg(), false, &*s.robot);
  ImuPdController imu_ctl(s.joints, s.cfg, PdStrategy::kAnkle, &*s.robot);
  SensorFrame in{};
  PolicyOutput a{}, b{};
  int steps = 0;
  rt::AllocScope scope;
  for (int i = 0; i < 6000; ++i) {
    const Estimate e = fall_estimate(i * 0.001, -1.5, 0.3);
    poise_ctl.step(e, in, i * kMs, a);
    imu_ctl.step(e, in, i * kMs, b);
    steps += (a.transition && a.state == BalanceState::kStepping) +
             (b.transition && b.state == BalanceState::kStepping);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(steps, 2);
}

}  // namespace
}  // namespace poise::policy
