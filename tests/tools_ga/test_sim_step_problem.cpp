// poise-ga steps (tools/ga/sim_step_problem.hpp, steps_config.hpp): the shipped config loads, an
// evaluation is deterministic, the policy's decision rule is the problem's (a push that tips the
// body slower than the answer's band plays nothing), and what the optimiser writes is what the
// policy's loader reads; sideways, the roll rate decides the way the push tips the torso, and
// the table's mirrored answer meets a push from the right.
#include <gtest/gtest.h>

#include <fstream>
#include <utility>

#include "policy/balance/step_table.hpp"
#include "rt/config_error.hpp"
#include "tools/ga/sim_step_problem.hpp"
#include "tools/ga/steps_config.hpp"

namespace poise::ga {
namespace {

const std::string kConfig = std::string(POISE_SOURCE_DIR) + "/tools/ga/steps.yaml";
const std::string kSideConfig = std::string(POISE_SOURCE_DIR) + "/tools/ga/steps_side.yaml";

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

TEST(SimStepProblem, is_deterministic_and_its_answer_is_what_the_policy_reads) {
  StepsConfig c = load_steps_config(kConfig);
  c.sim.settle_s = 0.5;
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
  // A push of another region, or from the other side, is an error naming it.
  std::ifstream in(kSideConfig);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Written elsewhere: its relative file names made absolute.
  for (std::size_t at; (at = text.find("../../")) != std::string::npos;)
    text.replace(at, 6, std::string(POISE_SOURCE_DIR) + "/");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"R9:16Nm@0.4,from=left",
                                                                     "R10:16Nm@0.4,from=left"},
                                 {"R9:16Nm@0.4,from=left", "R9:16Nm@0.4,from=right"}}) {
    std::string bad = text;
    bad.replace(bad.find(from), from.size(), to);
    const std::string path = ::testing::TempDir() + "bad_side_steps.yaml";
    std::ofstream(path) << bad;
    try {
      load_steps_config(path);
      ADD_FAILURE() << "no error for " << to;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("answers[0].pushes[0]"), std::string::npos) << e.what();
    }
  }
}

TEST(SimStepProblem, a_side_push_decides_on_the_roll_rate_the_way_it_tips_the_torso) {
  StepsConfig c = load_steps_config(kSideConfig);
  c.sim.settle_s = 0.5;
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

}  // namespace
}  // namespace poise::ga
