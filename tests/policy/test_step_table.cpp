// The step table (policy/balance/step_table.hpp): its one reader and writer, the side answers
// mirrored for pushes from the right, the answer's interpolation, and poise playing an answer
// open loop on a hard high chest push or a hard push at the side of the shoulder or the knee,
// through stepping -> landing -> returning -> standing with their reasons, allocation-free.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "policy/balance/policy_names.hpp"
#include "policy/balance/pose_controller.hpp"
#include "policy/balance/step_table.hpp"
#include "policy_fixture.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/config_error.hpp"

namespace poise::policy {
namespace {

using test::setup;
constexpr int64_t kMs = 1'000'000;

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

const char* kTable = R"(trigger_radps: 0.35
early_radps: 0.1
trigger_window_s: 0.05
answers:
  - group: chest
    direction: front
    rise_s: [0.015, 0.04]
    keys:
      - {t_s: 0.05, q: {l_hip_pitch: -0.2}}
      - {t_s: 0.3, q: {l_hip_pitch: -0.25}}
      - {t_s: 0.5, q: {}}
  - group: chest
    direction: front
    rise_s: [0.0, 0.015]
    keys:
      - {t_s: 0.1, q: {r_hip_pitch: -0.3, r_knee: 0.2, l_ankle_pitch: -0.1}}
      - {t_s: 0.4, q: {r_hip_pitch: -0.3, r_knee: 0.2, l_ankle_pitch: -0.1}}
      - {t_s: 0.7, q: {r_knee: 0.1}}
      - {t_s: 1.0, q: {}}
)";

// The chest table plus side answers, from the left: at the shoulder (two bands) and at the knee.
const std::string kSideTable = std::string(kTable) + R"(  - group: side_shoulder
    direction: from_left
    rise_s: [0.0, 0.02]
    keys:
      - {t_s: 0.06, q: {r_hip_roll: -0.2, r_ankle_roll: 0.15, l_knee: 0.3}}
      - {t_s: 0.2, q: {r_hip_roll: -0.2, r_ankle_roll: 0.15, l_knee: 0.3}}
      - {t_s: 0.4, q: {l_hip_pitch: -0.05}}
      - {t_s: 0.8, q: {}}
  - group: side_shoulder
    direction: from_left
    rise_s: [0.02, 0.03]
    keys:
      - {t_s: 0.08, q: {r_hip_roll: -0.1}}
      - {t_s: 0.2, q: {r_hip_roll: -0.1}}
      - {t_s: 0.6, q: {}}
  - group: side_knee
    direction: from_left
    rise_s: [0.0, 0.03]
    keys:
      - {t_s: 0.07, q: {l_hip_roll: 0.12, r_knee: 0.25}}
      - {t_s: 0.25, q: {l_hip_roll: 0.12, r_knee: 0.25}}
      - {t_s: 0.7, q: {}}
)";

StepTable table() { return load_step_table(write_temp("steps.yaml", kTable), setup().joints); }
StepTable side_table() {
  return load_step_table(write_temp("side_steps.yaml", kSideTable), setup().joints);
}

std::string error_of(const std::string& text) {
  try {
    load_step_table(write_temp("bad_steps.yaml", text), setup().joints);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StepTable, loads_the_answer_as_offsets_from_standing_by_direction) {
  const PolicyJoints& pj = setup().joints;
  const StepTable t = table();
  EXPECT_DOUBLE_EQ(t.trigger_radps, 0.35);
  EXPECT_DOUBLE_EQ(t.trigger_window_s, 0.05);
  EXPECT_DOUBLE_EQ(t.early_radps, 0.1);
  ASSERT_NE(t.answer(-1, 0.01), nullptr);  // falling backwards: pushed from the front
  EXPECT_EQ(t.answer(+1, 0.01), nullptr);  // no answer from behind
  EXPECT_EQ(t.answer(0, 0.01), nullptr);
  EXPECT_TRUE(t.has(-1));
  EXPECT_FALSE(t.has(+1));
  // The band picks the answer: a fast rise the second, a slower one the first, a slow one none.
  ASSERT_NE(t.answer(-1, 0.02), nullptr);
  EXPECT_EQ(t.answer(-1, 0.02)->n_keys, 3);
  EXPECT_EQ(t.answer(-1, 0.015), t.answer(-1, 0.02));
  EXPECT_EQ(t.answer(-1, 0.04), nullptr);
  const StepAnswer& a = *t.answer(-1, 0.01);
  ASSERT_EQ(a.n_keys, 4);
  EXPECT_DOUBLE_EQ(a.length_s(), 1.0);
  EXPECT_DOUBLE_EQ(a.keys[0].dq_rad[pj.index("r_hip_pitch")], -0.3);
  EXPECT_DOUBLE_EQ(a.keys[0].dq_rad[pj.index("l_ankle_pitch")], -0.1);
  EXPECT_DOUBLE_EQ(a.keys[0].dq_rad[pj.index("l_knee")], 0.0);
  EXPECT_DOUBLE_EQ(a.keys[2].dq_rad[pj.index("r_knee")], 0.1);
}

TEST(StepTable, the_writer_gives_back_what_the_reader_read) {
  const PolicyJoints& pj = setup().joints;
  const StepTable t = table();
  const std::string text = step_table_yaml(t, pj, "# a header\n");
  EXPECT_EQ(text.rfind("# a header\n", 0), 0u);
  const StepTable u = load_step_table(write_temp("steps_again.yaml", text), pj);
  EXPECT_DOUBLE_EQ(u.trigger_radps, t.trigger_radps);
  EXPECT_DOUBLE_EQ(u.early_radps, t.early_radps);
  EXPECT_DOUBLE_EQ(u.trigger_window_s, t.trigger_window_s);
  EXPECT_EQ(u.answer(+1, 0.01), nullptr);
  for (double rise : {0.01, 0.02}) {
    const StepAnswer& a = *t.answer(-1, rise);
    const StepAnswer* b = u.answer(-1, rise);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->rise_min_s, a.rise_min_s);
    EXPECT_EQ(b->rise_max_s, a.rise_max_s);
    ASSERT_EQ(b->n_keys, a.n_keys);
    for (int k = 0; k < a.n_keys; ++k) {
      EXPECT_DOUBLE_EQ(b->keys[k].t_s, a.keys[k].t_s);
      EXPECT_EQ(b->keys[k].dq_rad, a.keys[k].dq_rad);
    }
  }
}

TEST(StepTable, bad_tables_say_which_field_and_why) {
  const std::string base = R"(trigger_radps: 0.35
early_radps: 0.1
trigger_window_s: 0.05
answers:
  - group: chest
    direction: front
    rise_s: [0.0, 0.1]
    keys:
)";
  EXPECT_NE(error_of(base + "      - {t_s: 0.1, q: {r_knee: 0.2}}\n      - {t_s: 0.2, q: {}}\n")
                .find("answers[0].keys"),
            std::string::npos);  // fewer than three keys
  EXPECT_NE(error_of(base + "      - {t_s: 0.1, q: {r_knee: 0.2}}\n      - {t_s: 0.1, q: {}}\n"
                            "      - {t_s: 0.3, q: {}}\n")
                .find("times must increase"),
            std::string::npos);
  EXPECT_NE(error_of(base + "      - {t_s: 0.1, q: {r_knee: 0.2}}\n      - {t_s: 0.2, q: {}}\n"
                            "      - {t_s: 0.3, q: {r_knee: 0.01}}\n")
                .find("the last key must be the standing pose"),
            std::string::npos);
  EXPECT_NE(error_of(base + "      - {t_s: 0.1, q: {r_nose: 0.2}}\n      - {t_s: 0.2, q: {}}\n"
                            "      - {t_s: 0.3, q: {}}\n")
                .find("no such joint"),
            std::string::npos);
  EXPECT_NE(error_of(base + "      - {t_s: 0.1, q: {r_knee: 9.0}}\n      - {t_s: 0.2, q: {}}\n"
                            "      - {t_s: 0.3, q: {}}\n")
                .find("outside the joint limits"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kTable) +
                     "  - group: chest\n    direction: front\n    rise_s: [0.01, 0.02]\n"
                     "    keys: []\n")
                .find("overlaps another answer's band"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kTable) + "extra: 1\n").find("extra"), std::string::npos);
}

TEST(StepTable, side_answers_are_read_from_the_left_and_mirrored_for_the_right) {
  const PolicyJoints& pj = setup().joints;
  const StepTable t = side_table();
  EXPECT_TRUE(t.has_side());
  EXPECT_FALSE(table().has_side());
  const StepAnswer* l = t.side_answer(CoronalGroup::kShoulder, CoronalSide::kFromLeft, 0.01);
  const StepAnswer* r = t.side_answer(CoronalGroup::kShoulder, CoronalSide::kFromRight, 0.01);
  ASSERT_NE(l, nullptr);
  ASSERT_NE(r, nullptr);
  ASSERT_EQ(l->n_keys, 4);
  ASSERT_EQ(r->n_keys, 4);
  EXPECT_DOUBLE_EQ(l->keys[0].dq_rad[pj.index("r_hip_roll")], -0.2);
  EXPECT_DOUBLE_EQ(l->keys[0].dq_rad[pj.index("l_knee")], 0.3);
  // The mirror image: l_* <-> r_*, roll negated, pitch kept; the same times and band.
  EXPECT_DOUBLE_EQ(r->keys[0].dq_rad[pj.index("l_hip_roll")], 0.2);
  EXPECT_DOUBLE_EQ(r->keys[0].dq_rad[pj.index("l_ankle_roll")], -0.15);
  EXPECT_DOUBLE_EQ(r->keys[0].dq_rad[pj.index("r_knee")], 0.3);
  EXPECT_DOUBLE_EQ(r->keys[0].dq_rad[pj.index("r_hip_roll")], 0.0);
  EXPECT_DOUBLE_EQ(r->keys[2].dq_rad[pj.index("r_hip_pitch")], -0.05);
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(r->keys[k].t_s, l->keys[k].t_s);
  EXPECT_EQ(r->rise_min_s, l->rise_min_s);
  EXPECT_EQ(r->rise_max_s, l->rise_max_s);
  // Bands per group; the knee's own answer; nothing past the last band.
  EXPECT_EQ(t.side_answer(CoronalGroup::kShoulder, CoronalSide::kFromLeft, 0.025)->n_keys, 3);
  EXPECT_EQ(t.side_answer(CoronalGroup::kShoulder, CoronalSide::kFromLeft, 0.03), nullptr);
  const StepAnswer* k = t.side_answer(CoronalGroup::kKnee, CoronalSide::kFromRight, 0.025);
  ASSERT_NE(k, nullptr);
  EXPECT_DOUBLE_EQ(k->keys[1].dq_rad[pj.index("r_hip_roll")], -0.12);
  EXPECT_DOUBLE_EQ(k->keys[1].dq_rad[pj.index("l_knee")], 0.25);
  // The chest answers are untouched by the side ones.
  EXPECT_EQ(t.answer(-1, 0.01)->n_keys, 4);
  // The push's side: a high push tips the torso away from it, a low one towards it.
  EXPECT_EQ(StepTable::push_side(-1, true), CoronalSide::kFromLeft);
  EXPECT_EQ(StepTable::push_side(+1, true), CoronalSide::kFromRight);
  EXPECT_EQ(StepTable::push_side(+1, false), CoronalSide::kFromLeft);
  EXPECT_EQ(StepTable::push_side(-1, false), CoronalSide::kFromRight);
}

TEST(StepTable, the_writer_gives_back_the_side_answers_from_the_left_only) {
  const PolicyJoints& pj = setup().joints;
  const StepTable t = side_table();
  const std::string text = step_table_yaml(t, pj, "");
  EXPECT_EQ(text.find("from_right"), std::string::npos);
  EXPECT_NE(text.find("group: side_knee"), std::string::npos);
  const StepTable u = load_step_table(write_temp("side_again.yaml", text), pj);
  for (int g = 0; g < kCoronalGroups; ++g)
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < kMaxAnswers; ++k) {
        const StepAnswer& a = t.side[g][side][k];
        const StepAnswer& b = u.side[g][side][k];
        ASSERT_EQ(a.present, b.present) << g << side << k;
        EXPECT_EQ(a.rise_min_s, b.rise_min_s);
        EXPECT_EQ(a.rise_max_s, b.rise_max_s);
        ASSERT_EQ(a.n_keys, b.n_keys);
        for (int i = 0; i < a.n_keys; ++i) {
          EXPECT_DOUBLE_EQ(a.keys[i].t_s, b.keys[i].t_s);
          EXPECT_EQ(a.keys[i].dq_rad, b.keys[i].dq_rad);
        }
      }
}

TEST(StepTable, bad_side_answers_say_which_field_and_why) {
  const std::string head = std::string(kTable) + "  - group: side_shoulder\n    direction: ";
  const std::string rest =
      "\n    rise_s: [0.0, 0.02]\n    keys:\n      - {t_s: 0.1, q: {r_hip_roll: -0.2}}\n"
      "      - {t_s: 0.2, q: {}}\n      - {t_s: 0.3, q: {}}\n";
  EXPECT_EQ(error_of(head + "from_left" + rest), "");
  const std::string right = error_of(head + "from_right" + rest);
  EXPECT_NE(right.find("answers[2].direction"), std::string::npos) << right;
  EXPECT_NE(right.find("written for 'from_left'"), std::string::npos) << right;
  EXPECT_NE(error_of(head + "front" + rest).find("answers[2].direction"), std::string::npos);
  const std::string elbow = error_of(std::string(kTable) + "  - group: side_elbow\n" +
                                     "    direction: from_left" + rest);
  EXPECT_NE(elbow.find("answers[2].group"), std::string::npos) << elbow;
  // A chest answer's direction is front or behind, not a side.
  const std::string chest = error_of(std::string(kTable) + "  - group: chest\n" +
                                     "    direction: from_left" + rest);
  EXPECT_NE(chest.find("answers[2].direction"), std::string::npos) << chest;
  // Bands overlap within one side group only.
  const std::string twice = head + "from_left" + rest + "  - group: side_shoulder\n    direction: from_left" +
                            "\n    rise_s: [0.01, 0.03]\n    keys:\n      - {t_s: 0.1, q: {r_hip_roll: -0.2}}\n"
                            "      - {t_s: 0.2, q: {}}\n      - {t_s: 0.3, q: {}}\n";
  EXPECT_NE(error_of(twice).find("overlaps another answer's band for 'side_shoulder'"),
            std::string::npos);
  std::string other = twice;
  other.replace(other.rfind("side_shoulder"), 13, "side_knee");
  EXPECT_EQ(error_of(other), "");
}

TEST(StepTable, the_offset_is_linear_from_standing_through_the_keys_and_stays_at_the_last) {
  const PolicyJoints& pj = setup().joints;
  const StepTable t = table();
  const StepAnswer& a = *t.answer(-1, 0.01);
  const int hp = pj.index("r_hip_pitch"), kn = pj.index("r_knee");
  JointVec dq{};
  answer_offset(a, pj.nq, 0.0, dq);
  EXPECT_DOUBLE_EQ(dq[hp], 0.0);
  answer_offset(a, pj.nq, 0.05, dq);
  EXPECT_NEAR(dq[hp], -0.15, 1e-12);
  answer_offset(a, pj.nq, 0.25, dq);  // the landing held
  EXPECT_NEAR(dq[hp], -0.3, 1e-12);
  answer_offset(a, pj.nq, 0.55, dq);  // half-way to the recovering key
  EXPECT_NEAR(dq[hp], -0.15, 1e-12);
  EXPECT_NEAR(dq[kn], 0.15, 1e-12);
  answer_offset(a, pj.nq, 5.0, dq);
  for (int i = 0; i < pj.nq; ++i) EXPECT_EQ(dq[i], 0.0);
  EXPECT_EQ(answer_part(a, 0.05), 0);
  EXPECT_EQ(answer_part(a, 0.2), 1);
  EXPECT_EQ(answer_part(a, 0.8), 2);
  EXPECT_EQ(answer_part(a, 1.0), 3);
}

// poise with its step on and the test table; the capture step off (only the answers).
PolicyConfig answer_cfg() {
  PolicyConfig c = setup().cfg;
  c.step.enabled = true;
  c.step.capture = false;
  return c;
}

// 1 ms cycles: standing 1 s, then a push from the front detected at 1 s (the estimator's onset), the body
// falling backwards at pitch_rate_radps from then on for 60 ms, accel_fwd_mps2 along (the same
// sign as the rate and a chest push's size: a high push), then still.
Estimate chest_push(double t_s, double pitch_rate_radps, double accel_fwd_mps2 = -6.0) {
  Estimate e = test::quiet();
  const double dt = t_s - 1.0;
  if (dt >= 0 && dt < 0.06) {
    e = test::sagittal(4.0, 100.0, -1, pitch_rate_radps * std::min(1.0, dt / 0.03));
    e.accel_fwd_mps2 = accel_fwd_mps2;
    e.push_active = true;
    e.push_onset = dt < 0.001;  // the estimator's detection
    e.push_onset_ns = 1'000'000'000;
  }
  return e;
}

struct Played {
  std::vector<PolicyOutput> transitions;
  std::vector<JointVec> q;  // every cycle's command
  std::vector<BalanceState> state;
  int64_t decided_ms = -1;
};

Played play(PoseController& ctl, double pitch_rate_radps, double accel_fwd_mps2 = -6.0,
            int cycles = 5000) {
  SensorFrame in{};
  PolicyOutput o{};
  Played p;
  for (int i = 0; i < cycles; ++i) {
    ctl.step(chest_push(i * 0.001, pitch_rate_radps, accel_fwd_mps2), in, i * kMs, o);
    if (o.transition) p.transitions.push_back(o);
    if (o.transition && o.reason == TransitionReason::kHardPush) p.decided_ms = i;
    p.q.push_back(o.q_target_rad);
    p.state.push_back(o.state);
  }
  return p;
}

// The same for a push from the side detected at 1 s: the torso tips at roll_rate_radps (the
// estimate's base frame, about +x: positive tips it to the right) with accel_left_mps2 along.
// The region is left unclassified, as it is for 0.2 s after the onset.
Estimate side_push(double t_s, double roll_rate_radps, double accel_left_mps2) {
  Estimate e = test::quiet();
  const double dt = t_s - 1.0;
  if (dt >= 0 && dt < 0.06) {
    e.coronal_Nm = 4.0;
    e.coronal_rate_Nmps = 100.0;
    e.coronal_counts = 4.0 / 0.0021;
    e.coronal_counts_dif = 100.0 * 0.005 / 0.0021;
    e.roll_rate_radps = roll_rate_radps * std::min(1.0, dt / 0.03);
    e.coronal_dir = static_cast<int8_t>(roll_rate_radps > 0 ? -1 : 1);  // towards the left: +1
    e.accel_left_mps2 = accel_left_mps2;
    e.push_active = true;
    e.push_onset = dt < 0.001;
    e.push_onset_ns = 1'000'000'000;
  }
  return e;
}

Played play_side(PoseController& ctl, double roll_rate_radps, double accel_left_mps2,
                 int cycles = 4000) {
  SensorFrame in{};
  PolicyOutput o{};
  Played p;
  for (int i = 0; i < cycles; ++i) {
    ctl.step(side_push(i * 0.001, roll_rate_radps, accel_left_mps2), in, i * kMs, o);
    if (o.transition) p.transitions.push_back(o);
    if (o.transition && o.reason == TransitionReason::kHardPush) p.decided_ms = i;
    p.q.push_back(o.q_target_rad);
    p.state.push_back(o.state);
  }
  return p;
}

// The landing key held exactly, from 20 ms after the lunge's key to 20 ms before the landing's.
void expect_landing_of(const Played& p, const StepAnswer& a) {
  const PolicyJoints& pj = setup().joints;
  const JointVec stance = stance_command(pj, setup().cfg.stance);  // poise's standing command
  ASSERT_GE(p.decided_ms, 0);
  const auto from = p.decided_ms + static_cast<int64_t>(a.keys[0].t_s * 1e3) + 20;
  const auto to = p.decided_ms + static_cast<int64_t>(a.keys[1].t_s * 1e3) - 20;
  ASSERT_LT(from, to);
  for (int64_t ms = from; ms < to; ++ms)
    for (int i = 0; i < pj.nq; ++i)
      ASSERT_NEAR(p.q[ms][i], stance[i] + a.keys[1].dq_rad[i], 1e-12) << ms << " " << i;
}

TEST(PolicyStep, a_hard_push_from_the_side_plays_the_side_answer_its_height_and_side_pick) {
  const auto& s = setup();
  const StepTable t = side_table();
  // Passes 0.1 rad/s at 1005 ms and 0.35 at 1017.5 ms: a rise of 13 ms.
  const StepAnswer& shoulder_l =
      *t.side_answer(CoronalGroup::kShoulder, CoronalSide::kFromLeft, 0.013);
  const StepAnswer& shoulder_r =
      *t.side_answer(CoronalGroup::kShoulder, CoronalSide::kFromRight, 0.013);
  const StepAnswer& knee_l = *t.side_answer(CoronalGroup::kKnee, CoronalSide::kFromLeft, 0.013);
  {
    // At the shoulder from the left: the torso tips to the right the way it is shoved (high).
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    const Played p = play_side(ctl, +0.6, -3.0);
    EXPECT_EQ(p.decided_ms, 1018);
    std::vector<std::pair<BalanceState, TransitionReason>> seen;
    for (const PolicyOutput& o : p.transitions) seen.emplace_back(o.state, o.reason);
    const std::vector<std::pair<BalanceState, TransitionReason>> want = {
        {BalanceState::kCountering, TransitionReason::kPushDetected},
        {BalanceState::kStepping, TransitionReason::kHardPush},
        {BalanceState::kLanding, TransitionReason::kFootPlaced},
        {BalanceState::kReturning, TransitionReason::kLandingPlayed},
        {BalanceState::kStanding, TransitionReason::kBackAtStance}};
    EXPECT_EQ(seen, want);
    expect_landing_of(p, shoulder_l);
    EXPECT_EQ(p.state.back(), BalanceState::kStanding);
    for (int i = 0; i < s.joints.nq; ++i)
      EXPECT_NEAR(p.q.back()[i], stance_command(s.joints, s.cfg.stance)[i], 1e-9);
  }
  {
    // The same from the right: the mirrored answer.
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    expect_landing_of(play_side(ctl, -0.6, +3.0), shoulder_r);
  }
  {
    // At the knee from the left: the legs are driven to the right, the torso tips to the left
    // (against its shove: low), towards the push.
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    const Played p = play_side(ctl, -0.6, -3.0);
    EXPECT_EQ(p.decided_ms, 1018);
    expect_landing_of(p, knee_l);
    EXPECT_EQ(p.state.back(), BalanceState::kStanding);
  }
}

TEST(PolicyStep, no_side_answer_for_a_slow_side_fall_a_pitching_torso_or_a_table_without_them) {
  const auto& s = setup();
  const StepTable t = side_table();
  {
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    EXPECT_EQ(play_side(ctl, +0.3, -3.0).decided_ms, -1);  // never reaches 0.35 rad/s
  }
  {
    // A rate past 0.1 rad/s at once and at 0.35 only 43 ms later: a rise beyond every band.
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    SensorFrame in{};
    PolicyOutput o{};
    bool stepped = false;
    for (int i = 0; i < 3000; ++i) {
      Estimate e = side_push(i * 0.001, +0.6, -3.0);
      const double dt = i * 0.001 - 1.0;
      if (e.push_active) e.roll_rate_radps = 0.11 + 0.25 * dt / 0.045;
      ctl.step(e, in, i * kMs, o);
      stepped = stepped || o.state == BalanceState::kStepping;
    }
    EXPECT_FALSE(stepped);
  }
  {
    // A torso that pitches about as fast as it rolls (a hard shove on one leg from the front):
    // no side answer, though the roll alone would play the shoulder's.
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    SensorFrame in{};
    PolicyOutput o{};
    bool stepped = false;
    for (int i = 0; i < 3000; ++i) {
      Estimate e = side_push(i * 0.001, +0.6, -3.0);
      if (e.push_active) e.pitch_rate_radps = 0.5 * e.roll_rate_radps;  // above 0.4 of it
      ctl.step(e, in, i * kMs, o);
      stepped = stepped || o.state == BalanceState::kStepping;
    }
    EXPECT_FALSE(stepped);
    // Below the share it does.
    PolicyConfig c = answer_cfg();
    c.step.answer_side_pitch_share = 0.6;
    PoseController wide(s.joints, s.table, c, false, &*s.robot, &t);
    stepped = false;
    for (int i = 0; i < 3000; ++i) {
      Estimate e = side_push(i * 0.001, +0.6, -3.0);
      if (e.push_active) e.pitch_rate_radps = 0.5 * e.roll_rate_radps;
      wide.step(e, in, i * kMs, o);
      stepped = stepped || o.state == BalanceState::kStepping;
    }
    EXPECT_TRUE(stepped);
  }
  {
    // With only chest answers a side push plays nothing.
    const StepTable chest = table();
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &chest);
    EXPECT_EQ(play_side(ctl, +0.6, -3.0).decided_ms, -1);
  }
}

TEST(PolicyStep, a_hard_chest_push_plays_its_answer_open_loop_and_returns_to_standing) {
  const auto& s = setup();
  const StepTable t = table();
  PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
  const Played p = play(ctl, -0.6);
  // Detected at 1000 ms; judged high 10 ms later; the rate passes 0.1 rad/s at 1005 ms and
  // reaches 0.35 rad/s at 1017.5 ms: a rise of 13 ms, the fast band's answer.
  EXPECT_EQ(p.decided_ms, 1018);
  std::vector<std::pair<BalanceState, TransitionReason>> seen;
  for (const PolicyOutput& o : p.transitions) seen.emplace_back(o.state, o.reason);
  const std::vector<std::pair<BalanceState, TransitionReason>> want = {
      {BalanceState::kCountering, TransitionReason::kPushDetected},
      {BalanceState::kStepping, TransitionReason::kHardPush},
      {BalanceState::kLanding, TransitionReason::kFootPlaced},
      {BalanceState::kReturning, TransitionReason::kLandingPlayed},
      {BalanceState::kStanding, TransitionReason::kBackAtStance}};
  EXPECT_EQ(seen, want);
  // The landing is held exactly as the table says: no feedback on either leg (the body's rate
  // is zero then anyway, so look at it while the push still tips the body: 40-60 ms in).
  const PolicyJoints& pj = s.joints;
  const StepAnswer& a = *t.answer(-1, 0.013);
  for (int64_t ms = p.decided_ms + 120; ms < p.decided_ms + 380; ++ms)
    for (int i = 0; i < pj.nq; ++i)
      ASSERT_NEAR(p.q[ms][i], ctl.stance()[i] + a.keys[1].dq_rad[i], 1e-12) << ms << " " << i;
  // During the lunge, while the body still tips backwards (the gyro says so), the stance ankle
  // (left) follows the table alone, as the limiter lets it: no feedback answers the swing.
  // The command at the decision (countering's pose and feedback) fades out over the lunge.
  const int la = pj.index("l_ankle_pitch");
  const double from = p.q[p.decided_ms][la];
  EXPECT_GT(std::abs(from - pj.standing_rad[la]), 0.01);  // the feedback had moved it
  EXPECT_EQ(p.q[p.decided_ms], p.q[p.decided_ms - 1]);
  for (int64_t ms = p.decided_ms + 1; ms < 1060; ++ms) {
    const double w = static_cast<double>(ms - p.decided_ms) * 1e-3 / a.keys[0].t_s;
    const double want_rad =
        pj.standing_rad[la] + w * a.keys[0].dq_rad[la] + (1 - w) * (from - pj.standing_rad[la]);
    ASSERT_NEAR(p.q[ms][la], want_rad, 1e-9) << ms;
  }
  // Back in the stance, the command is poise's standing command (the usual last approach).
  EXPECT_EQ(p.state.back(), BalanceState::kStanding);
  for (int i = 0; i < pj.nq; ++i) EXPECT_NEAR(p.q.back()[i], ctl.stance()[i], 1e-9);
}

TEST(PolicyStep, the_rise_time_picks_the_answer) {
  const auto& s = setup();
  const StepTable t = table();
  PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
  // Peak 0.4 rad/s: 0.1 passed at 1007.5 ms, 0.35 at 1026.25 ms: a rise of 19 ms, the slow band.
  const Played p = play(ctl, -0.4);
  EXPECT_EQ(p.decided_ms, 1027);
  const StepAnswer& slow = *t.answer(-1, 0.019);
  const int hp = s.joints.index("l_hip_pitch");
  // 200 ms in: 60 % of the way from the lunge key (50 ms) to the landing key (300 ms).
  const double w = (0.2 - 0.05) / 0.25;
  EXPECT_NEAR(
      p.q[p.decided_ms + 200][hp],
      s.joints.standing_rad[hp] + (1 - w) * slow.keys[0].dq_rad[hp] + w * slow.keys[1].dq_rad[hp],
      1e-9);
  EXPECT_EQ(p.state.back(), BalanceState::kStanding);
}

TEST(PolicyStep, the_answer_is_decided_before_the_damped_law_sees_the_push) {
  // From behind the currents' torque passes the law's onset after the body already tips: the
  // estimator's onset and the gyro decide, from standing.
  const auto& s = setup();
  const StepTable t = table();
  PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
  SensorFrame in{};
  PolicyOutput o{};
  std::vector<std::pair<BalanceState, TransitionReason>> seen;
  for (int i = 0; i < 1100; ++i) {
    Estimate e = chest_push(i * 0.001, -0.6);
    e.sagittal_Nm = 0.5 * s.cfg.damped.onset_Nm;
    ctl.step(e, in, i * kMs, o);
    if (o.transition) seen.emplace_back(o.prev_state, o.reason);
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front(), std::make_pair(BalanceState::kStanding, TransitionReason::kHardPush));
}

TEST(PolicyStep, no_answer_for_a_slow_fall_a_low_push_or_a_push_from_behind_without_one) {
  const auto& s = setup();
  const StepTable t = table();
  {
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    EXPECT_EQ(play(ctl, -0.3).decided_ms, -1);  // never reaches 0.35 rad/s
  }
  {
    // A rate that passes 0.1 rad/s at once and 0.35 only 43 ms later: a rise beyond every band.
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    SensorFrame in{};
    PolicyOutput o{};
    bool stepped = false;
    for (int i = 0; i < 3000; ++i) {
      Estimate e = chest_push(i * 0.001, -0.6);
      const double dt = i * 0.001 - 1.0;
      if (e.push_active) e.pitch_rate_radps = -(0.11 + 0.25 * dt / 0.045);
      ctl.step(e, in, i * kMs, o);
      stepped = stepped || o.state == BalanceState::kStepping;
    }
    EXPECT_FALSE(stepped);
  }
  {
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    EXPECT_EQ(play(ctl, -0.6, +2.0).decided_ms, -1);  // judged low
  }
  {
    // A shove on the legs: the torso tips as fast, the height test's integral reads it high (the
    // acceleration has the rate's sign), but the torso hardly accelerates.
    const double low_mps2 = -0.5 * answer_cfg().step.answer_high_mps2;
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    EXPECT_EQ(play(ctl, -0.6, low_mps2).decided_ms, -1);
    PolicyConfig c = answer_cfg();
    c.step.answer_high_mps2 = 0.25 * answer_cfg().step.answer_high_mps2;
    PoseController played(s.joints, s.table, c, false, &*s.robot, &t);
    EXPECT_EQ(play(played, -0.6, low_mps2).decided_ms, 1018);  // the same push, a lower bar
  }
  {
    PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
    // Falling forwards (pushed from behind): the table has no answer.
    SensorFrame in{};
    PolicyOutput o{};
    bool stepped = false;
    for (int i = 0; i < 3000; ++i) {
      Estimate e = chest_push(i * 0.001, 0.6, 6.0);
      if (e.push_active) e.sagittal_dir = +1;
      ctl.step(e, in, i * kMs, o);
      stepped = stepped || o.state == BalanceState::kStepping;
    }
    EXPECT_FALSE(stepped);
  }
  {
    // With the step off the table is not played.
    PolicyConfig off = answer_cfg();
    off.step.enabled = false;
    PoseController ctl(s.joints, s.table, off, false, &*s.robot, &t);
    EXPECT_EQ(play(ctl, -0.6).decided_ms, -1);
  }
}

TEST(PolicyStep, standing_again_after_an_answer_it_counters_pushes_once_the_baseline_is_new) {
  // What the currents read right after a step is the old stance's baseline: standing again, the
  // law counters nothing until the estimate says the baseline was learned again in the new
  // stance (baseline_learnings grew since the step), or at the latest step.quiet_after_s later.
  const auto& s = setup();
  const StepTable t = table();
  PolicyConfig quiet = answer_cfg(), none = answer_cfg();
  ASSERT_GT(quiet.step.quiet_after_s, 1.0);
  none.step.quiet_after_s = 0.0;
  constexpr int64_t kFrom_ms = 300;     // the torque from 0.3 s after standing again
  constexpr int64_t kRelearn_ms = 700;  // the relearned case: the baseline is new from here
  enum Case { kQuiet, kNone, kRelearned };
  for (Case c : {kQuiet, kNone, kRelearned}) {
    const PolicyConfig& cfg = c == kNone ? none : quiet;
    PoseController ctl(s.joints, s.table, cfg, false, &*s.robot, &t);
    SensorFrame in{};
    PolicyOutput o{};
    int64_t stood_ms = -1, countered_ms = -1;
    for (int i = 0; i < 12000 && countered_ms < 0; ++i) {
      Estimate e = chest_push(i * 0.001, -0.6);
      // A steady torque beyond the law's onset, rising, no tipping.
      if (stood_ms >= 0 && i >= stood_ms + kFrom_ms)
        e = test::sagittal(2.0 * cfg.damped.onset_Nm, 10.0 * cfg.damped.rising_Nmps, -1, 0.0);
      e.baseline_learnings = 1;
      if (c == kRelearned && stood_ms >= 0 && i >= stood_ms + kRelearn_ms) e.baseline_learnings = 2;
      ctl.step(e, in, i * kMs, o);
      if (o.transition && o.reason == TransitionReason::kBackAtStance && stood_ms < 0) stood_ms = i;
      if (stood_ms >= 0 && o.state == BalanceState::kCountering) countered_ms = i - stood_ms;
    }
    ASSERT_GE(stood_ms, 0);
    const int64_t expected_ms = c == kQuiet  ? static_cast<int64_t>(quiet.step.quiet_after_s * 1e3)
                                : c == kNone ? kFrom_ms
                                             : kRelearn_ms;
    EXPECT_GE(countered_ms, expected_ms) << c;
    EXPECT_LE(countered_ms, expected_ms + 20) << c;
  }
}

TEST(PolicyStep, playing_an_answer_allocates_nothing) {
  ASSERT_TRUE(rt::alloc_counting_active());
  const auto& s = setup();
  const StepTable t = table();
  PoseController ctl(s.joints, s.table, answer_cfg(), false, &*s.robot, &t);
  SensorFrame in{};
  PolicyOutput o{};
  int played = 0;
  {
    rt::AllocScope scope;
    for (int i = 0; i < 3000; ++i) {
      ctl.step(chest_push(i * 0.001, -0.6), in, i * kMs, o);
      played += o.transition && o.reason == TransitionReason::kHardPush;
    }
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(played, 1);
  }
  // A side answer (at the shoulder from the right: mirrored) and one at the knee, through the
  // same decision and player.
  const StepTable st = side_table();
  for (const double accel_left : {+3.0, -3.0}) {
    PoseController side(s.joints, s.table, answer_cfg(), false, &*s.robot, &st);
    played = 0;
    rt::AllocScope scope;
    for (int i = 0; i < 3000; ++i) {
      side.step(side_push(i * 0.001, -0.6, accel_left), in, i * kMs, o);
      played += o.transition && o.reason == TransitionReason::kHardPush;
    }
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(played, 1);
  }
}

}  // namespace
}  // namespace poise::policy
