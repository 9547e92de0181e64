// poise-ga steps (tools/ga/sim_step_problem.hpp, steps_config.hpp): the shipped config loads, an
// evaluation is deterministic, the policy's decision rule is the problem's (a push that tips the
// body slower than the answer's band plays nothing; closed loop, a shove on the shin that tips the
// torso as fast plays nothing either, as in poise), the second swing is scored, and what the
// optimiser writes is what the policy's loader reads; sideways, the roll rate decides the way the
// push tips the torso, and the table's mirrored answer meets a push from the right.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <utility>

#include "policy/balance/step_table.hpp"
#include "rt/config_error.hpp"
#include "tools/ga/sim_step_problem.hpp"
#include "tools/ga/steps_config.hpp"

namespace poise::ga {
namespace {

const std::string kConfig = std::string(POISE_SOURCE_DIR) + "/tools/ga/steps.yaml";
// Closed loop (the estimator trained, the sim settled 12 s), over many sizes.
const std::string kClosed = std::string(POISE_SOURCE_DIR) + "/tools/ga/steps_sizes_closed.yaml";
const std::string kSideConfig = std::string(POISE_SOURCE_DIR) + "/tools/ga/steps_side.yaml";
// The side answers' closed-loop size check (the sim settled 12 s, as in the campaign).
const std::string kSideClosed =
    std::string(POISE_SOURCE_DIR) + "/tools/ga/steps_side_sizes_closed.yaml";

SimStepProblem problem(const StepsConfig& c, std::size_t cell, std::vector<sim::PushSpec> pushes) {
  StepProblemSettings s = c.s;
  s.slot = c.cells[cell].slot;
  s.lunge_start = c.cells[cell].lunge_start;
  s.rise_min_s = c.cells[cell].rise_min_s;
  s.rise_max_s = c.cells[cell].rise_max_s;
  s.after_s = 1.0;  // shorter runs; the tests compare runs with each other
  return SimStepProblem(c.sim, std::move(pushes), c.joints, s, c.est, c.pj, c.policy, 1);
}

TEST(StepsConfig, the_shipped_config_has_the_ten_leg_joints_and_bands_for_both_directions) {
  const StepsConfig c = load_steps_config(kConfig);
  EXPECT_EQ(c.joints.size(), 10U);
  int front = 0, behind = 0;
  for (const StepCell& cell : c.cells) {
    EXPECT_FALSE(cell.slot.side);
    (cell.slot.dir == policy::StepDir::kFront ? front : behind)++;
    EXPECT_LT(cell.rise_min_s, cell.rise_max_s);
    EXPECT_EQ(cell.lunge_start.size(), c.joints.size());
    EXPECT_FALSE(cell.pushes.empty());
  }
  EXPECT_GE(front, 1);
  EXPECT_GE(behind, 1);
}

TEST(StepsConfig, a_bad_field_is_a_config_error) {
  EXPECT_THROW(load_steps_config("/nonexistent/steps.yaml"), ConfigError);
  std::ifstream in(kConfig);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = ::testing::TempDir() + "bad_steps.yaml";
  std::ofstream(path) << text << "surprise: 1\n";
  try {
    load_steps_config(path);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("surprise"), std::string::npos) << e.what();
  }
}

std::size_t cell_of(const StepsConfig& c, policy::StepDir d) {
  for (std::size_t i = 0; i < c.cells.size(); ++i)
    if (!c.cells[i].slot.side && c.cells[i].slot.dir == d) return i;
  ADD_FAILURE() << "no cell";
  return 0;
}

TEST(SimStepProblem, is_deterministic_and_its_answer_is_what_the_policy_reads) {
  StepsConfig c = load_steps_config(kConfig);
  const SimStepProblem p = problem(c, 0, {c.cells[0].pushes.front()});
  const std::vector<double> x = p.initial_guess();
  ASSERT_EQ(x.size(), p.dimension());
  const StepOutcome a = p.simulate(x), b = p.simulate(x);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.triggered, 1);  // the band's own push tips the body fast enough
  const policy::StepAnswer ans = p.answer(x);
  ASSERT_EQ(ans.n_keys, 4);
  for (int k = 1; k < 4; ++k) EXPECT_GT(ans.keys[k].t_s, ans.keys[k - 1].t_s);
  for (int j = 0; j < c.pj.nq; ++j) EXPECT_EQ(ans.keys[3].dq_rad[j], 0.0);
  policy::StepTable t;
  t.trigger_radps = c.s.trigger_radps;
  t.early_radps = c.s.early_radps;
  t.trigger_window_s = c.s.trigger_window_s;
  c.cells[0].slot.of(t)[0] = ans;
  const std::string path = ::testing::TempDir() + "steps_written.yaml";
  std::ofstream(path) << policy::step_table_yaml(t, c.pj, "# test\n");
  const policy::StepTable u = policy::load_step_table(path, c.pj);
  const policy::StepAnswer* back =
      c.cells[0].slot.answer(u, 0.5 * (ans.rise_min_s + ans.rise_max_s));
  ASSERT_NE(back, nullptr);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < c.pj.nq; ++j)
      EXPECT_NEAR(back->keys[k].dq_rad[j], ans.keys[k].dq_rad[j],
                  1e-5 * std::abs(ans.keys[k].dq_rad[j]) + 1e-12);
}

TEST(SimStepProblem, a_push_too_gentle_for_the_band_plays_nothing) {
  const StepsConfig c = load_steps_config(kConfig);
  // A soft chest push from the same side: the body never tips at trigger_radps.
  sim::PushSpec soft = c.cells[0].pushes.front();
  soft.value = 1.0;
  const SimStepProblem p = problem(c, 0, {soft});
  const SimStepProblem::One r = p.run(p.answer(p.initial_guess()), soft);
  EXPECT_FALSE(r.triggered);
  EXPECT_FALSE(r.fallen);
  EXPECT_TRUE(r.stance);
}

TEST(SimStepProblem, its_parameters_are_the_inverse_of_its_answer) {
  const StepsConfig c = load_steps_config(kConfig);
  const SimStepProblem p = problem(c, 0, {c.cells[0].pushes.front()});
  const std::vector<double> x = p.initial_guess();
  const std::vector<double> y = p.parameters(p.answer(x));
  ASSERT_EQ(y.size(), x.size());
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(y[i], x[i], 1e-12) << i;
}

TEST(SimStepProblem, closed_loop_it_decides_as_poise_does_and_open_loop_on_the_gyro_alone) {
  StepsConfig c = load_steps_config(kClosed);
  ASSERT_TRUE(c.s.closed_loop);
  const std::size_t behind = cell_of(c, policy::StepDir::kBehind);
  // A hard shove on the right shin from the front: the torso tips forwards as fast as after a
  // chest push from behind, but it hardly accelerates (StepSettings::answer_high_mps2).
  sim::PushSpec shin = c.cells[behind].pushes.front();
  shin.region = 5;
  shin.has_from = true;
  shin.from_deg = 0.0;
  shin.value = 13.0;
  const SimStepProblem closed = problem(c, behind, {shin});
  const policy::StepAnswer a = closed.answer(closed.initial_guess());
  EXPECT_FALSE(closed.run(a, shin).triggered);
  // The band's own chest push is answered.
  EXPECT_TRUE(closed.run(a, c.cells[behind].pushes.back()).triggered);
  c.s.closed_loop = false;
  const SimStepProblem open = problem(c, behind, {shin});
  EXPECT_TRUE(open.run(a, shin).triggered);
}

TEST(SimStepProblem, a_second_swing_scores_worse_by_its_share_of_the_limit) {
  StepsConfig c = load_steps_config(kClosed);
  const std::size_t behind = cell_of(c, policy::StepDir::kBehind);
  // 9 N·m from behind: the stance holds it, no step, and over the run's 3.5 s the body comes back
  // past upright.
  sim::PushSpec push = c.cells[behind].pushes.front();
  push.value = 9.0;
  StepProblemSettings s = c.s;
  s.slot.dir = policy::StepDir::kBehind;
  s.swing_weight = 0.0;
  const SimStepProblem p0(c.sim, {push}, c.joints, s, c.est, c.pj, c.policy, 1);
  const policy::StepAnswer a = p0.answer(p0.initial_guess());
  const SimStepProblem::One r0 = p0.run(a, push);
  s.swing_weight = 0.3;
  const SimStepProblem p1(c.sim, {push}, c.joints, s, c.est, c.pj, c.policy, 1);
  const SimStepProblem::One r1 = p1.run(a, push);
  ASSERT_FALSE(r0.fallen);
  EXPECT_EQ(r0.second_swing_deg, r1.second_swing_deg);
  EXPECT_GT(r0.first_swing_deg, 1.0);
  EXPECT_GT(r0.second_swing_deg, 0.0);
  const double limit = std::max(c.s.swing_min_deg, c.s.swing_fraction * r0.first_swing_deg);
  EXPECT_NEAR(r1.objective - r0.objective, 0.3 * std::min(1.0, r0.second_swing_deg / limit),
              1e-12);
  EXPECT_EQ(r0.second_swing, r0.second_swing_deg > limit);
  if (r0.second_swing) {
    EXPECT_FALSE(r0.stance);
  }
}

TEST(StepsConfig, the_side_config_has_both_side_groups_from_the_left_with_their_regions) {
  const StepsConfig c = load_steps_config(kSideConfig);
  EXPECT_EQ(c.joints.size(), 10U);
  int shoulder = 0, knee = 0;
  for (const StepCell& cell : c.cells) {
    ASSERT_TRUE(cell.slot.side);
    EXPECT_EQ(cell.slot.from, policy::CoronalSide::kFromLeft);
    const bool sh = cell.slot.group == policy::CoronalGroup::kShoulder;
    (sh ? shoulder : knee)++;
    for (const sim::PushSpec& p : cell.pushes) EXPECT_EQ(p.region, sh ? 9 : 10);
  }
  EXPECT_GE(shoulder, 1);
  EXPECT_GE(knee, 1);
  // Closed loop, an answer from the left is also scored on pushes from the right (its mirror
  // meets them): the robot need not be its own mirror.
  ASSERT_TRUE(c.s.closed_loop);
  ASSERT_GE(c.cells[0].pushes.size(), 2U);
  EXPECT_GT(std::sin(c.cells[0].pushes[0].from_deg * M_PI / 180.0), 0.5);
  EXPECT_LT(std::sin(c.cells[0].pushes[1].from_deg * M_PI / 180.0), -0.5);
  // A push of another region, from the front, or from the other side open loop (where the
  // answer is played as written) is an error naming it.
  std::ifstream in(kSideConfig);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Written elsewhere: its relative file names made absolute.
  for (std::size_t at; (at = text.find("../../")) != std::string::npos;)
    text.replace(at, 6, std::string(POISE_SOURCE_DIR) + "/");
  struct Bad {
    std::string from, to, where;
  };
  for (const Bad& b : {Bad{"R9:16Nm@1.5,from=left", "R10:16Nm@1.5,from=left", "pushes[0]"},
                       Bad{"R9:16Nm@1.5,from=left", "R9:16Nm@1.5,from=front", "pushes[0]"},
                       Bad{"closed_loop: true", "closed_loop: false", "pushes[1]"}}) {
    std::string bad = text;
    bad.replace(bad.find(b.from), b.from.size(), b.to);
    const std::string path = ::testing::TempDir() + "bad_side_steps.yaml";
    std::ofstream(path) << bad;
    try {
      load_steps_config(path);
      ADD_FAILURE() << "no error for " << b.to;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("answers[0]." + b.where), std::string::npos) << e.what();
    }
  }
}

TEST(SimStepProblem, a_side_push_decides_on_the_roll_rate_the_way_it_tips_the_torso) {
  StepsConfig c = load_steps_config(kSideConfig);
  c.sim.settle_s = 0.5;
  c.s.closed_loop = false;  // the gyro's own rule, as the policy's (closed loop: the policy)
  for (StepCell& cell : c.cells) cell.rise_min_s = 0, cell.rise_max_s = 0.026;  // any such push
  std::size_t sh = 0, kn = 0;
  for (std::size_t i = 0; i < c.cells.size(); ++i)
    (c.cells[i].slot.group == policy::CoronalGroup::kShoulder ? sh : kn) = i;
  const sim::PushSpec shoulder = sim::parse_push_spec("R9:20Nm@0.4,from=left");
  const sim::PushSpec knee = sim::parse_push_spec("R10:20Nm@0.4,from=left");
  // At the shoulder the torso tips away from the push, at the knee towards it: each slot's rule
  // decides on its own push and not on the other's.
  {
    const SimStepProblem p = problem(c, sh, {shoulder});
    EXPECT_TRUE(p.run(p.answer(p.initial_guess()), shoulder).triggered);
    EXPECT_FALSE(p.run(p.answer(p.initial_guess()), knee).triggered);
  }
  {
    const SimStepProblem p = problem(c, kn, {knee});
    EXPECT_TRUE(p.run(p.answer(p.initial_guess()), knee).triggered);
    EXPECT_FALSE(p.run(p.answer(p.initial_guess()), shoulder).triggered);
  }
  // From the right, the table's mirror of the left answer is what a table check plays.
  const SimStepProblem left = problem(c, sh, {shoulder});
  policy::StepAnswer a = left.answer(left.initial_guess());
  a.rise_min_s = 0, a.rise_max_s = 1;
  policy::StepTable t;
  t.trigger_radps = c.s.trigger_radps;
  t.early_radps = c.s.early_radps;
  t.trigger_window_s = c.s.trigger_window_s;
  c.cells[sh].slot.of(t)[0] = a;
  policy::mirror_side_answers(t, c.pj);
  StepsConfig r = c;
  r.cells[sh].slot.from = policy::CoronalSide::kFromRight;
  const sim::PushSpec from_right = sim::parse_push_spec("R9:20Nm@0.4,from=right");
  const SimStepProblem right = problem(r, sh, {from_right});
  const SimStepProblem::One one = right.run_table(t, from_right);
  EXPECT_TRUE(one.triggered);
  EXPECT_GT(one.rise_ms, 0.0);
  // The same push from the left with the slot from the right: the torso tips the other way.
  EXPECT_FALSE(right.run_table(t, shoulder).triggered);
}

TEST(SimStepProblem, with_the_sway_preload_a_knee_push_tips_the_torso_alike_from_either_side) {
  // The settled robot leans against one edge of its roll servos' deadband. Commanded upright, a
  // push at the knee from one side meets the servos at once and one from the other side first
  // crosses their band: in the closed loop the torso's roll rate rises 7 ms faster from the left.
  // With poise's sway preload (StanceSettings) the two sides rise alike.
  StepsConfig c = load_steps_config(kSideClosed);
  ASSERT_TRUE(c.s.closed_loop);
  ASSERT_GT(c.policy.stance.sway_preload_rad, 0.0);
  std::size_t kn = c.cells.size();
  for (std::size_t i = 0; i < c.cells.size(); ++i)
    if (c.cells[i].slot.group == policy::CoronalGroup::kKnee &&
        c.cells[i].slot.from == policy::CoronalSide::kFromLeft)
      kn = i;
  ASSERT_LT(kn, c.cells.size());
  const sim::PushSpec left = sim::parse_push_spec("R10:18Nm@1.5,from=left");
  const sim::PushSpec right = sim::parse_push_spec("R10:18Nm@1.5,from=right");
  auto rise_ms = [&](const StepsConfig& k, const sim::PushSpec& push) {
    const SimStepProblem p = problem(k, kn, {push});
    // A knee answer whose band no push reaches: the policy decides on the rise and plays nothing.
    policy::StepAnswer a = p.answer(p.initial_guess());
    a.rise_min_s = 0, a.rise_max_s = 0.001;
    policy::StepTable t;
    t.trigger_radps = k.s.trigger_radps;
    t.early_radps = k.s.early_radps;
    t.trigger_window_s = k.s.trigger_window_s;
    k.cells[kn].slot.of(t)[0] = a;
    policy::mirror_side_answers(t, k.pj);
    const SimStepProblem::One one = p.run_table(t, push);
    EXPECT_FALSE(one.triggered);
    return one.rise_ms;
  };
  const double l = rise_ms(c, left), r = rise_ms(c, right);
  EXPECT_GT(l, 10.0);
  EXPECT_NEAR(l, r, 2.0);
  StepsConfig bare = c;
  bare.policy.stance.sway_preload_rad = 0.0;
  const double l0 = rise_ms(bare, left), r0 = rise_ms(bare, right);
  EXPECT_GT(l0, 10.0);
  EXPECT_GE(r0 - l0, 5.0);
}

}  // namespace
}  // namespace poise::ga
