#include <gtest/gtest.h>

#include "rt/config_error.hpp"
#include "tools/ga/poses_config.hpp"
#include "tools/ga/sim_pose_problem.hpp"

namespace poise::ga {
namespace {

const std::string kConfig = std::string(POISE_SOURCE_DIR) + "/tools/ga/poses.yaml";

PosesConfig shipped() {
  PosesConfig c = load_poses_config(kConfig);
  c.sim.settle_s = 0.5;  // shorter runs; the test compares runs with each other
  c.timeline.hold_s = 1.2;
  return c;
}

SimPoseProblem cell_problem(const PosesConfig& c, const std::string& name) {
  for (const PoseCell& cell : c.cells) {
    if (cell.name == name) return SimPoseProblem(c.sim, cell.spec, c.joints, c.timeline, c.score);
  }
  throw std::runtime_error("no cell " + name);
}

TEST(PosesConfig, the_shipped_config_has_the_ten_leg_joints_and_standing_inside_the_bounds) {
  const PosesConfig c = load_poses_config(kConfig);
  EXPECT_EQ(c.joints.size(), 10U);
  EXPECT_GE(c.cells.size(), 4U);
  SimPoseProblem p(c.sim, c.cells[0].spec, c.joints, c.timeline, c.score);
  const std::vector<double> q = p.initial_guess();
  ASSERT_EQ(q.size(), 10U);
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_GE(q[i], p.lower()(static_cast<Eigen::Index>(i)));
    EXPECT_LE(q[i], p.upper()(static_cast<Eigen::Index>(i)));
  }
}

TEST(PosesConfig, a_missing_file_is_a_config_error) {
  EXPECT_THROW(load_poses_config("/nonexistent/poses.yaml"), ConfigError);
}

TEST(SimPoseProblem, is_deterministic_and_the_standing_pose_survives_a_soft_push) {
  const PosesConfig c = shipped();
  const SimPoseProblem p = cell_problem(c, "chest_front_soft");
  const std::vector<double> q = p.standing();
  const PoseOutcome a = p.simulate(q);
  const PoseOutcome b = p.simulate(q);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_FALSE(a.fallen);
  EXPECT_LT(a.objective, 1.1);  // a stand scores in [0, 1 + w_I]
  EXPECT_GT(a.mean_current_A, 0.0);
}

TEST(SimPoseProblem, a_pose_at_the_bounds_falls_and_scores_worse_than_standing) {
  const PosesConfig c = shipped();
  const SimPoseProblem p = cell_problem(c, "chest_front_medium");
  std::vector<double> wild(p.dimension());
  for (std::size_t i = 0; i < wild.size(); ++i) {
    // Hips fully back, knees straight, ankles fully forward: a lean nothing can hold.
    wild[i] = (i % 5 == 1) ? p.upper()(static_cast<Eigen::Index>(i))
                           : p.lower()(static_cast<Eigen::Index>(i));
  }
  const PoseOutcome w = p.simulate(wild);
  const PoseOutcome s = p.simulate(p.standing());
  EXPECT_TRUE(w.fallen);
  EXPECT_GE(w.objective, 2.0);
  EXPECT_LT(s.objective, w.objective);
}

}  // namespace
}  // namespace poise::ga
