#include <gtest/gtest.h>

#include "tests/tools_ga/guessed_sphere.hpp"
#include "tools/ga/test_function.hpp"
#include "tools/ga/thesis_ga.hpp"
#include "tools/ga/thread_evaluator.hpp"

namespace poise::ga {
namespace {

using test::GuessedSphere;

struct GaRun {
  std::vector<double> trace;
  OptimiseResult result;
  std::uint64_t counted;
};

GaRun run_ga(const ThesisGaConfig& config, std::uint64_t seed, TestFunctionId id, std::size_t dim,
             std::uint64_t budget, std::size_t threads = 1) {
  TestFunction f(id, dim, seed);
  ThreadEvaluator evaluator(threads);
  ConvergenceTrace trace(budget);
  const OptimiseResult r = run_thesis_ga(config, seed, f, evaluator, trace);
  return {trace.best_so_far(), r, f.evaluations()};
}

TEST(ThesisGa, same_seed_gives_the_same_run_and_another_seed_another) {
  const GaRun a = run_ga({}, 17, TestFunctionId::kRastrigin, 10, 2000);
  const GaRun b = run_ga({}, 17, TestFunctionId::kRastrigin, 10, 2000);
  const GaRun c = run_ga({}, 18, TestFunctionId::kRastrigin, 10, 2000);
  EXPECT_EQ(a.trace, b.trace);
  EXPECT_EQ(a.result.best_x, b.result.best_x);
  EXPECT_NE(a.trace, c.trace);
}

TEST(ThesisGa, threads_give_the_same_run_as_one_thread) {
  // Quartic: its noise depends on the evaluation index, so a mis-numbered batch would show.
  const GaRun one = run_ga({}, 5, TestFunctionId::kQuartic, 8, 1500, 1);
  const GaRun two = run_ga({}, 5, TestFunctionId::kQuartic, 8, 1500, 2);
  const GaRun four = run_ga({}, 5, TestFunctionId::kQuartic, 8, 1500, 4);
  EXPECT_EQ(one.trace, two.trace);
  EXPECT_EQ(one.trace, four.trace);
}

TEST(ThesisGa, uses_exactly_the_budget_even_mid_generation) {
  const GaRun r = run_ga({}, 1, TestFunctionId::kSphere, 4, 1234);
  EXPECT_EQ(r.trace.size(), 1234U);
  EXPECT_EQ(r.counted, 1234U);  // counted in the function itself: nothing evaluated past it
  EXPECT_EQ(r.result.evaluations, 1234U);
  EXPECT_EQ(r.result.generations, (1234U - 50U + 49U) / 50U);
}

TEST(ThesisGa, best_so_far_never_worsens_and_matches_the_reported_best) {
  const GaRun r = run_ga({}, 3, TestFunctionId::kRosenbrock, 5, 3000);
  for (std::size_t k = 1; k < r.trace.size(); ++k) ASSERT_LE(r.trace[k], r.trace[k - 1]);
  const std::vector<double> x(r.result.best_x.data(), r.result.best_x.data() + 5);
  EXPECT_EQ(test_function_value(TestFunctionId::kRosenbrock, x), r.result.best_f);
}

TEST(ThesisGa, converges_on_sphere_in_two_dimensions_to_the_best_point_of_its_grid) {
  // 10 bits a parameter on [-100, 100]: 0 is not on the grid; the nearest grid points are
  // +-100/1023 from it, so the best value the coding can reach is 2 (100/1023)^2.
  const double grid_floor = 2.0 * (100.0 / 1023.0) * (100.0 / 1023.0);
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    const GaRun r = run_ga({}, seed, TestFunctionId::kSphere, 2, 20000);
    EXPECT_NEAR(r.result.best_f, grid_floor, 1e-12) << "seed " << seed;
    EXPECT_LT(r.result.best_f, 1e-2 * r.trace[49]) << "seed " << seed;  // vs the initial best
  }
}

TEST(ThesisGa, the_initial_guess_is_the_first_candidate) {
  GuessedSphere f;
  ThreadEvaluator evaluator(1);
  ConvergenceTrace trace(100);
  run_thesis_ga({}, 1, f, evaluator, trace);
  // 3.0 on a 10-bit grid over [-4, 6]: 0.7 * 1023 = 716.1, so the nearest point is 716/1023.
  const double grid = -4.0 + 10.0 * 716.0 / 1023.0;
  EXPECT_NEAR(trace.best_so_far()[0], 3 * (grid - 3.0) * (grid - 3.0), 1e-12);
}

TEST(ThesisGa, rejects_a_bad_configuration) {
  TestFunction f(TestFunctionId::kSphere, 2);
  ThreadEvaluator evaluator(1);
  ConvergenceTrace trace(100);
  ThesisGaConfig bad;
  bad.bits_per_parameter = 0;
  EXPECT_THROW(run_thesis_ga(bad, 1, f, evaluator, trace), std::invalid_argument);
  bad = {};
  bad.mutation_rate = 1.5;
  EXPECT_THROW(run_thesis_ga(bad, 1, f, evaluator, trace), std::invalid_argument);
}

}  // namespace
}  // namespace poise::ga
