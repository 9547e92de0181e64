#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "policy/balance/pose_controller.hpp"
#include "policy_fixture.hpp"
#include "rt/alloc_counter.hpp"

namespace poise::policy {
namespace {

using test::kDt_ns;
using test::setup;

// A push lasting 0.2 s peaking at peak_Nm, the body rotating for 0.5 s after it, then quiet.
Estimate push_at(double t_s, double peak_Nm, int8_t dir) {
  if (t_s < 0 || t_s > 0.8) return test::quiet();
  const double rise = 0.1;
  double tau = 0, rate = 0;
  if (t_s < rise)
    tau = peak_Nm * t_s / rise, rate = peak_Nm / rise;
  else if (t_s < 2 * rise)
    tau = peak_Nm * (2 * rise - t_s) / rise, rate = -peak_Nm / rise;
  const double gyro = t_s < 0.5 ? 0.8 * std::sin(t_s / 0.5 * M_PI) : 0.0;
  return test::sagittal(tau, rate, dir, dir * gyro);
}

struct Trace {
  std::vector<PolicyOutput> out;
  std::vector<bool> settling;
};

Trace run_push(PolicyStage& ctl, double peak_Nm, int8_t dir, double duration_s = 4.0) {
  Trace tr;
  SensorFrame in{};
  PolicyOutput o{};
  const int n = static_cast<int>(duration_s / 0.005);
  for (int i = 0; i < n; ++i) {
    ctl.step(push_at(i * 0.005 - 0.1, peak_Nm, dir), in, i * kDt_ns, o);
    tr.out.push_back(o);
    const auto* pc = dynamic_cast<PoseController*>(&ctl);
    tr.settling.push_back(pc && pc->settling());
  }
  return tr;
}

std::vector<TransitionReason> reasons(const Trace& tr) {
  std::vector<TransitionReason> r;
  for (const auto& o : tr.out)
    if (o.transition) r.push_back(o.reason);
  return r;
}

TEST(PoiseController, front_push_runs_the_whole_cycle_with_reasons_and_returns_to_standing) {
  const auto& s = setup();
  PoseController ctl(s.joints, s.table, test::law_cfg(), false);
  const Trace tr = run_push(ctl, 1.5, -1);
  const std::vector<TransitionReason> want = {
      TransitionReason::kPushDetected, TransitionReason::kCurrentsSteady,
      TransitionReason::kCurrentsFalling, TransitionReason::kBackAtStance};
  EXPECT_EQ(reasons(tr), want);
  EXPECT_EQ(tr.out.back().state, BalanceState::kStanding);
  for (int i = 0; i < s.joints.nq; ++i)
    EXPECT_EQ(tr.out.back().q_target_rad[i], ctl.stance()[i]);
  double peak = 0;
  for (const auto& o : tr.out) peak = std::max(peak, o.progress);
  EXPECT_GT(peak, 0.5);
}

TEST(PoiseController, front_push_squats_and_leans_forward) {
  const auto& s = setup();
  PoseController ctl(s.joints, s.table, test::law_cfg(), false);
  const Trace tr = run_push(ctl, 1.5, -1, 0.5);
  const auto& q = tr.out.back().q_target_rad;
  const int knee = s.joints.leg[kLegLeft][kKnee], hip = s.joints.leg[kLegLeft][kHipPitch];
  EXPECT_GT(q[knee], s.joints.standing_rad[knee] + 0.05);
  EXPECT_LT(q[hip], s.joints.standing_rad[hip] - 0.05);
}

TEST(PoiseController, return_never_swings_past_standing_and_ends_from_the_approach_side) {
  const auto& s = setup();
  for (int8_t dir : {int8_t{-1}, int8_t{1}}) {
    PoseController ctl(s.joints, s.table, test::law_cfg(), false);
    const Trace tr = run_push(ctl, 2.5, dir);
    double last_progress = 2;
    JointVec last_q{};
    bool was_settling = false;
    for (size_t k = 0; k < tr.out.size(); ++k) {
      const auto& o = tr.out[k];
      if (o.state == BalanceState::kReturning) {
        EXPECT_LE(o.progress, last_progress + 1e-12) << "progress rose on the way back";
        EXPECT_GE(o.progress, 0.0);
        last_progress = o.progress;
      }
      if (tr.settling[k]) {
        for (int i = 0; i < s.joints.nq; ++i) {
          // The last approach comes from the approach point's side of the stance and only moves
          // towards the stance.
          const double side = ctl.approach_point()[i] - ctl.stance()[i];
          ASSERT_NE(side, 0.0) << s.joints.names[i];
          EXPECT_GE((o.q_target_rad[i] - ctl.stance()[i]) * side, 0.0)
              << s.joints.names[i];
          if (was_settling) {
            EXPECT_LE(std::abs(o.q_target_rad[i] - ctl.stance()[i]),
                      std::abs(last_q[i] - ctl.stance()[i]) + 1e-15);
          }
        }
        was_settling = true;
        last_q = o.q_target_rad;
      }
    }
    EXPECT_TRUE(was_settling);
    EXPECT_EQ(tr.out.back().state, BalanceState::kStanding);
  }
}

TEST(PoiseController, stands_with_the_sway_preload_mirror_symmetric_and_the_thesis_without) {
  const auto& s = setup();
  const auto& pj = s.joints;
  // The step answers' preload (the shipped poise.yaml stands without it).
  auto cfg = s.cfg;
  cfg.stance.sway_preload_rad = 0.005;
  const double p = cfg.stance.sway_preload_rad;
  SensorFrame in{};
  PolicyOutput o{};
  PoseController ctl(pj, s.table, cfg, false);
  PoseController thesis(pj, s.table, cfg, true);
  PolicyOutput ot{};
  for (int i = 0; i < 20; ++i) {
    ctl.step(test::quiet(), in, i * kDt_ns, o);
    thesis.step(test::quiet(), in, i * kDt_ns, ot);
  }
  ASSERT_EQ(o.state, BalanceState::kStanding);
  // The left leg's roll joints sway the pelvis to the left (hip -p, ankle +p: the sole stays
  // level), the right leg's to the right; nothing else moves.
  JointVec want = pj.standing_rad;
  want[pj.leg[kLegLeft][kHipRoll]] -= p;
  want[pj.leg[kLegLeft][kAnkleRoll]] += p;
  want[pj.leg[kLegRight][kHipRoll]] += p;
  want[pj.leg[kLegRight][kAnkleRoll]] -= p;
  EXPECT_EQ(o.q_target_rad, want);
  EXPECT_EQ(ctl.stance(), want);
  // The mirror of the preloaded stance is itself: a push from the right meets the mirror of
  // what one from the left meets.
  for (int i = 0; i < pj.nq; ++i) {
    const int m = pj.mirror[i];
    EXPECT_NEAR(want[m] - pj.standing_rad[m], pj.mirror_sign[i] * (want[i] - pj.standing_rad[i]),
                1e-15)
        << pj.names[i];
  }
  EXPECT_EQ(ot.q_target_rad, pj.standing_rad);
  EXPECT_EQ(thesis.stance(), pj.standing_rad);
}

TEST(PoiseController, approach_point_keeps_the_soles_flat_the_lean_and_the_symmetry) {
  const auto& s = setup();
  const auto& pj = s.joints;
  PoseController ctl(pj, s.table, s.cfg, false);
  const JointVec& a = ctl.approach_point();
  const auto d = [&](int leg, int slot) {
    const int i = pj.leg[leg][slot];
    return a[i] - pj.standing_rad[i];
  };
  for (int leg = 0; leg < 2; ++leg) {
    EXPECT_NEAR(d(leg, kHipPitch) + d(leg, kKnee) + d(leg, kAnklePitch), 0.0, 1e-12);
    EXPECT_NEAR(d(leg, kHipRoll) + d(leg, kAnkleRoll), 0.0, 1e-12);
    EXPECT_GT(std::abs(d(leg, kKnee)), 0.0);
  }
  for (int slot = 0; slot < kLegSlots; ++slot) {
    const int i = pj.leg[kLegLeft][slot];
    EXPECT_NEAR(d(kLegRight, slot), pj.mirror_sign[i] * d(kLegLeft, slot), 1e-12);
  }
}

TEST(PoiseController, feedback_damps_the_sway_with_stabilising_sign_and_is_silent_when_still) {
  const auto& s = setup();
  const auto& pj = s.joints;
  const FeedbackSettings& f = s.cfg.feedback;
  ASSERT_GT(f.ankle_kd_pitch, 0.0);
  PoseController ctl(pj, s.table, s.cfg, false);
  SensorFrame in{};
  PolicyOutput o{};
  int i = 0;
  // Standing still with gyro noise inside the deadband: exactly the stance.
  for (; i < 50; ++i) {
    Estimate e = test::quiet();
    e.pitch_rate_radps = (i % 2 ? 0.9 : -0.9) * f.deadband_radps;
    e.roll_rate_radps = -e.pitch_rate_radps;
    ctl.step(e, in, i * kDt_ns, o);
    ASSERT_EQ(o.q_target_rad, ctl.stance());
  }
  // Falling forwards (pitch rate > 0): both ankles and hips pitch up (+), which turns the body
  // above them backwards, against the fall.
  Estimate e = test::quiet();
  e.pitch_rate_radps = 0.5;
  for (int k = 0; k < 100; ++k, ++i) ctl.step(e, in, i * kDt_ns, o);
  const double w = 0.5 - f.deadband_radps;
  for (int leg = 0; leg < 2; ++leg) {
    const int ap = pj.leg[leg][kAnklePitch], hp = pj.leg[leg][kHipPitch];
    EXPECT_NEAR(o.q_target_rad[ap], pj.standing_rad[ap] + f.ankle_kd_pitch * w, 1e-12);
    EXPECT_NEAR(o.q_target_rad[hp], pj.standing_rad[hp] + f.hip_kd_pitch * w, 1e-12);
  }
}

namespace {
// A push from the front seen by the currents, the torso turning backwards at 0.1 rad/s and its
// specific force changed by accel_fwd_mps2 (negative: shoved backwards, so a high push; positive:
// the legs are driven out backwards from under it, a low one). Returns, per cycle while
// countering or holding, the time since the detection and the feedback's offsets at the left
// ankle pitch and hip pitch (the command minus standing minus the pose's own offset).
struct FeedbackSample {
  double t_s, ankle_rad, hip_rad;
};
std::vector<FeedbackSample> feedback_during_push(double accel_fwd_mps2) {
  const auto& s = setup();
  const auto& pj = s.joints;
  PoseController ctl(pj, s.table, s.cfg, false);
  SensorFrame in{};
  PolicyOutput o{};
  const int ap = pj.leg[kLegLeft][kAnklePitch], hp = pj.leg[kLegLeft][kHipPitch];
  Estimate e = test::quiet();
  e.pitch_rate_radps = -0.1;
  int i = 0;
  for (; i < 20; ++i) ctl.step(e, in, i * kDt_ns, o);
  EXPECT_EQ(o.state, BalanceState::kStanding);
  EXPECT_NEAR(
      o.q_target_rad[ap],
      pj.standing_rad[ap] - s.cfg.feedback.ankle_kd_pitch * (0.1 - s.cfg.feedback.deadband_radps),
      1e-12);  // standing: the standing gain only (the rate is small: no speed limit)
  e = test::sagittal(3.0 * s.cfg.damped.onset_Nm, 50.0, -1, -0.1);
  e.accel_fwd_mps2 = accel_fwd_mps2;
  ctl.step(e, in, i++ * kDt_ns, o);
  EXPECT_EQ(o.reason, TransitionReason::kPushDetected);
  const int64_t t_push = (i - 1) * kDt_ns;
  std::vector<FeedbackSample> out;
  for (; i < 200; ++i) {
    ctl.step(e, in, i * kDt_ns, o);
    if (o.state != BalanceState::kCountering && o.state != BalanceState::kHolding) break;
    const auto& p = ctl.law().plane(kSagittal);
    const auto& entry = s.table.sagittal(SagittalGroup::kChest, SagittalDir::kFront, p.bin);
    out.push_back({static_cast<double>(i * kDt_ns - t_push) * 1e-9,
                   o.q_target_rad[ap] - pj.standing_rad[ap] - p.progress * entry[ap],
                   o.q_target_rad[hp] - pj.standing_rad[hp] - p.progress * entry[hp]});
  }
  return out;
}
}  // namespace

TEST(PoiseController, a_high_push_raises_the_ankle_damping_once_judged_high_until_boost_s) {
  const FeedbackSettings& f = setup().cfg.feedback;
  ASSERT_GT(f.push_ankle_kd_pitch, 0.0);
  ASSERT_GT(f.boost_s, f.low_push_window_s + 0.02);
  const double w = 0.1 - f.deadband_radps;
  bool saw_wait = false, saw_boost = false, saw_end = false;
  for (const FeedbackSample& x : feedback_during_push(-2.0)) {
    // Before the verdict (the first low_push_window_s) the standing gain; then the boost.
    const bool judged = x.t_s >= f.low_push_window_s - 1e-9;
    const bool boosted = judged && x.t_s < f.boost_s;
    EXPECT_NEAR(x.ankle_rad, -(f.ankle_kd_pitch + (boosted ? f.push_ankle_kd_pitch : 0.0)) * w,
                1e-9)
        << "t " << x.t_s;
    EXPECT_NEAR(x.hip_rad, -f.hip_kd_pitch * w, 1e-9) << "t " << x.t_s;
    saw_wait = saw_wait || !judged;
    saw_boost = saw_boost || boosted;
    saw_end = saw_end || (judged && !boosted);
  }
  EXPECT_TRUE(saw_wait);
  EXPECT_TRUE(saw_boost);
  EXPECT_TRUE(saw_end);
}

TEST(PoiseController, a_low_push_is_damped_with_the_low_gains_and_never_boosted) {
  const FeedbackSettings& f = setup().cfg.feedback;
  ASSERT_NE(f.low_ankle_kd_pitch, f.ankle_kd_pitch + f.push_ankle_kd_pitch);
  const double w = 0.1 - f.deadband_radps;
  int judged_cycles = 0;
  for (const FeedbackSample& x : feedback_during_push(+2.0)) {
    const bool judged = x.t_s >= f.low_push_window_s - 1e-9;
    EXPECT_NEAR(x.ankle_rad, -(judged ? f.low_ankle_kd_pitch : f.ankle_kd_pitch) * w, 1e-9)
        << "t " << x.t_s;
    EXPECT_NEAR(x.hip_rad, -(judged ? f.low_hip_kd_pitch : f.hip_kd_pitch) * w, 1e-9)
        << "t " << x.t_s;
    judged_cycles += judged;
  }
  EXPECT_GT(judged_cycles, 20);
}

TEST(PoiseController, comes_back_to_the_identical_stance_after_different_pushes) {
  const auto& s = setup();
  PoseController ctl(s.joints, s.table, s.cfg, false);
  SensorFrame in{};
  PolicyOutput o{};
  std::vector<JointVec> ends;
  int64_t t = 0;
  for (auto [peak, dir] : {std::pair{1.0, -1}, std::pair{2.5, 1}, std::pair{1.8, -1}}) {
    for (int i = 0; i < 800; ++i, t += kDt_ns)
      ctl.step(push_at(i * 0.005 - 0.1, peak, static_cast<int8_t>(dir)), in, t, o);
    EXPECT_EQ(o.state, BalanceState::kStanding);
    ends.push_back(o.q_target_rad);
  }
  EXPECT_EQ(ends[0], ends[1]);
  EXPECT_EQ(ends[1], ends[2]);
}

TEST(PoiseController, sagittal_and_coronal_pushes_compose_by_adding_their_poses) {
  const auto& s = setup();
  PoseController ctl(s.joints, s.table, test::law_cfg(), false);
  SensorFrame in{};
  PolicyOutput o{};
  for (int i = 0; i < 200; ++i) {  // 1 s of a steady angled push: holding, limiter converged
    Estimate e = test::sagittal(i < 10 ? 0.1 * i : 1.0, i < 10 ? 20.0 : 0.0, -1);
    e.coronal_Nm = i < 10 ? 0.08 * i : 0.8;
    e.coronal_rate_Nmps = i < 10 ? 16.0 : 0.0;
    e.coronal_dir = 1;
    ctl.step(e, in, i * kDt_ns, o);
  }
  ASSERT_EQ(o.state, BalanceState::kHolding);
  const auto& ps = ctl.law().plane(kSagittal);
  const auto& pc = ctl.law().plane(kCoronal);
  ASSERT_TRUE(ps.engaged && pc.engaged);
  const JointVec& ds = s.table.sagittal(SagittalGroup::kChest, SagittalDir::kFront, ps.bin);
  const JointVec& dc = s.table.coronal(CoronalGroup::kShoulder, CoronalSide::kFromRight, pc.bin);
  for (int i = 0; i < s.joints.nq; ++i)
    EXPECT_NEAR(o.q_target_rad[i],
                ctl.stance()[i] + ps.progress * ds[i] + pc.progress * dc[i], 1e-9)
        << s.joints.names[i];
}

TEST(ThesisController, mult_law_advances_by_a_sqrt_rise_plus_b_present) {
  const auto& s = setup();
  PoseController ctl(s.joints, s.table, s.cfg, true);
  SensorFrame in{};
  PolicyOutput o{};
  ctl.step(test::quiet(), in, 0, o);
  Estimate e = test::quiet();
  e.sagittal_counts = 500;
  e.sagittal_counts_dif = 100;
  e.sagittal_dir = 1;  // falling forwards: 350 is enough
  ctl.step(e, in, kDt_ns, o);
  EXPECT_EQ(o.state, BalanceState::kCountering);
  const auto& t = s.cfg.thesis;
  EXPECT_NEAR(o.progress, t.in_scale * (t.a * std::sqrt(100.0) + t.b * 500), 1e-12);
}

TEST(ThesisController, backwards_fall_needs_the_higher_threshold) {
  const auto& s = setup();
  for (auto [counts, dir, counters] : {std::tuple{500.0, -1, false}, std::tuple{1100.0, -1, true},
                                       std::tuple{360.0, 1, true}, std::tuple{340.0, 1, false}}) {
    PoseController ctl(s.joints, s.table, s.cfg, true);
    SensorFrame in{};
    PolicyOutput o{};
    Estimate e = test::quiet();
    e.sagittal_counts = counts;
    e.sagittal_counts_dif = 50;
    e.sagittal_dir = static_cast<int8_t>(dir);
    ctl.step(e, in, 0, o);
    EXPECT_EQ(o.state == BalanceState::kCountering, counters) << counts << " counts, dir " << dir;
  }
}

TEST(ThesisController, returns_to_standing_after_the_currents_fall) {
  const auto& s = setup();
  PoseController ctl(s.joints, s.table, s.cfg, true);
  const Trace tr = run_push(ctl, 2.5, -1, 5.0);
  bool countered = false;
  for (const auto& o : tr.out) countered = countered || o.state == BalanceState::kCountering;
  EXPECT_TRUE(countered);
  EXPECT_EQ(tr.out.back().state, BalanceState::kStanding);
}

TEST(PoseControllers, unsafe_estimate_goes_to_the_safe_stance_and_recovers) {
  const auto& s = setup();
  for (bool thesis : {false, true}) {
    PoseController ctl(s.joints, s.table, s.cfg, thesis);
    SensorFrame in{};
    PolicyOutput o{};
    int i = 0;
    for (; i < 40; ++i) ctl.step(push_at(i * 0.005, 2.5, -1), in, i * kDt_ns, o);
    ASSERT_NE(o.state, BalanceState::kStanding);
    Estimate bad = push_at(i * 0.005, 2.5, -1);
    bad.flags = kEstCurrentStale;
    const JointVec before = o.q_target_rad;
    ctl.step(bad, in, i++ * kDt_ns, o);
    EXPECT_EQ(o.state, BalanceState::kSafe);
    EXPECT_EQ(o.reason, TransitionReason::kEstimateInvalid);
    for (int j = 0; j < s.joints.nq; ++j)
      EXPECT_LE(std::abs(o.q_target_rad[j] - before[j]), s.cfg.safe.speed_radps * 0.005 + 1e-12);
    JointVec prev = o.q_target_rad;
    for (int k = 0; k < 300; ++k, ++i) {
      ctl.step(bad, in, i * kDt_ns, o);
      for (int j = 0; j < s.joints.nq; ++j)
        EXPECT_LE(std::abs(o.q_target_rad[j] - prev[j]), s.cfg.safe.speed_radps * 0.005 + 1e-12);
      prev = o.q_target_rad;
    }
    EXPECT_EQ(o.q_target_rad, ctl.stance());
    int recovered_at = -1;
    for (int k = 0; k < 100; ++k, ++i) {
      ctl.step(test::quiet(), in, i * kDt_ns, o);
      if (o.transition && o.reason == TransitionReason::kEstimateRecovered) recovered_at = k;
    }
    EXPECT_EQ(recovered_at, s.cfg.safe.recover_cycles - 1);
    EXPECT_EQ(o.state, BalanceState::kStanding);
    Estimate fallen = test::quiet();
    fallen.flags = kEstFallen;
    ctl.step(fallen, in, i * kDt_ns, o);
    EXPECT_EQ(o.reason, TransitionReason::kFallen);
  }
}

TEST(Baselines, ankle_and_hip_strategies_move_only_their_joints_by_the_pd_law) {
  const auto& s = setup();
  const auto& pj = s.joints;
  for (const char* name : {"ankle", "hip"}) {
    auto ctl = make_controller(name, pj, s.table, s.cfg);
    const PdSettings& pd = std::string(name) == "ankle" ? s.cfg.ankle : s.cfg.hip;
    const int slot = std::string(name) == "ankle" ? kAnklePitch : kHipPitch;
    const int roll_slot = std::string(name) == "ankle" ? kAnkleRoll : kHipRoll;
    SensorFrame in{};
    PolicyOutput o{};
    // Standing with the IMU reading a 0.02 rad lean: that is the reference, no offset.
    Estimate e = test::quiet();
    e.tilt_pitch_rad = 0.02;
    e.tilt_roll_rad = -0.01;
    int i = 0;
    for (; i < 50; ++i) ctl->step(e, in, i * kDt_ns, o);
    EXPECT_EQ(o.state, BalanceState::kStanding);
    EXPECT_EQ(o.q_target_rad, pj.standing_rad);
    // Tilted forwards by 0.05 more and rotating forwards; tilted to the robot's left by 0.04 more
    // (tilt_roll_rad is positive towards the left, i.e. -0.04 about +x) and rolling right.
    e.tilt_pitch_rad = 0.07;
    e.pitch_rate_radps = 0.2;
    e.tilt_roll_rad = 0.03;
    e.roll_rate_radps = 0.1;
    // The first cycle still finds the controller standing: the reference moves by k of the step.
    const double k = 0.005 / (0.5 + 0.005);
    for (int n = 0; n < 100; ++n, ++i) ctl->step(e, in, i * kDt_ns, o);
    EXPECT_EQ(o.state, BalanceState::kCountering);
    const double pitch = pd.kp_pitch * 0.05 * (1 - k) + pd.kd_pitch * 0.2;
    const double roll = pd.kp_roll * -0.04 * (1 - k) + pd.kd_roll * 0.1;
    for (int j = 0; j < pj.nq; ++j) {
      double want = pj.standing_rad[j];
      for (int leg = 0; leg < 2; ++leg) {
        if (j == pj.leg[leg][slot]) want += pitch;
        if (j == pj.leg[leg][roll_slot]) want += roll;
      }
      EXPECT_NEAR(o.q_target_rad[j], want, 1e-12) << name << " " << pj.names[j];
    }
  }
}

TEST(Baselines, passive_holds_the_stance_whatever_the_estimate) {
  const auto& s = setup();
  auto ctl = make_controller("passive", s.joints, s.table, s.cfg);
  SensorFrame in{};
  PolicyOutput o{};
  for (int i = 0; i < 300; ++i) {
    ctl->step(push_at(i * 0.005, 3.0, 1), in, i * kDt_ns, o);
    EXPECT_EQ(o.q_target_rad, s.joints.standing_rad);
  }
}

TEST(PolicyStep, allocates_nothing_for_every_controller) {
  ASSERT_TRUE(rt::alloc_counting_active());
  const auto& s = setup();
  for (const auto& name : controller_names()) {
    auto ctl = make_controller(name, s.joints, s.table, s.cfg, &*s.robot);
    SensorFrame in{};
    PolicyOutput o{};
    Estimate bad = test::quiet();
    bad.flags = kEstImuStale;
    rt::AllocScope scope;
    for (int i = 0; i < 2000; ++i) {
      const Estimate e =
          (i % 700 == 650) ? bad : push_at((i % 700) * 0.005, 2.0, i % 1400 < 700 ? 1 : -1);
      ctl->step(e, in, i * kDt_ns, o);
    }
    EXPECT_EQ(scope.allocations(), 0u) << name;
  }
}

}  // namespace
}  // namespace poise::policy
