#include <gtest/gtest.h>

#include "tests/tools_ga/guessed_sphere.hpp"
#include "tools/ga/pagmo_optimiser.hpp"
#include "tools/ga/test_function.hpp"

namespace poise::ga {
namespace {

using test::GuessedSphere;

constexpr PagmoAlgorithm kAll[] = {PagmoAlgorithm::kCmaes, PagmoAlgorithm::kSga,
                                   PagmoAlgorithm::kDe, PagmoAlgorithm::kPso};

TEST(PagmoOptimiser, every_algorithm_is_cut_at_exactly_the_budget) {
  for (const auto algo : kAll) {
    TestFunction f(TestFunctionId::kSphere, 5);
    ConvergenceTrace trace(1234);
    const OptimiseResult r = run_pagmo(algo, 50, 1, f, trace);
    EXPECT_EQ(r.evaluations, 1234U) << pagmo_algorithm_name(algo);
    EXPECT_GE(f.evaluations(), 1234U);  // pagmo may finish its last generation
    EXPECT_LT(f.evaluations(), 1234U + 2 * 50U);
    EXPECT_EQ(trace.offered(), f.evaluations());  // every evaluation went through the trace
  }
}

TEST(PagmoOptimiser, same_seed_gives_the_same_run) {
  for (const auto algo : kAll) {
    TestFunction f(TestFunctionId::kQuartic, 6, 9), g(TestFunctionId::kQuartic, 6, 9);
    ConvergenceTrace a(800), b(800);
    run_pagmo(algo, 50, 9, f, a);
    run_pagmo(algo, 50, 9, g, b);
    EXPECT_EQ(a.best_so_far(), b.best_so_far()) << pagmo_algorithm_name(algo);
  }
}

TEST(PagmoOptimiser, cmaes_solves_sphere_in_five_dimensions) {
  TestFunction f(TestFunctionId::kSphere, 5);
  ConvergenceTrace trace(3000);
  const OptimiseResult r = run_pagmo(PagmoAlgorithm::kCmaes, 50, 2, f, trace);
  EXPECT_LT(r.best_f, 1e-6);
}

TEST(PagmoOptimiser, an_initial_sample_is_counted_in_the_budget_reproducible_and_used) {
  TestFunction f(TestFunctionId::kSphere, 5);
  ConvergenceTrace a(1000), b(1000), none(1000);
  const OptimiseResult r = run_pagmo(PagmoAlgorithm::kCmaes, 10, 3, f, a, 0.3, 200);
  run_pagmo(PagmoAlgorithm::kCmaes, 10, 3, f, b, 0.3, 200);
  run_pagmo(PagmoAlgorithm::kCmaes, 10, 3, f, none, 0.3, 0);
  EXPECT_EQ(r.evaluations, 1000U);  // the sample is part of the budget, nothing evaluated twice
  EXPECT_EQ(a.best_so_far(), b.best_so_far());     // reproducible
  EXPECT_NE(a.best_so_far(), none.best_so_far());  // the sample changes the run
  EXPECT_LT(r.best_f, 1e-4);                       // and CMA-ES still converges after it
}

TEST(PagmoOptimiser, the_initial_guess_is_the_first_candidate_and_the_budget_still_exact) {
  for (const auto algo : kAll) {
    GuessedSphere f;
    ConvergenceTrace trace(500);
    const OptimiseResult r = run_pagmo(algo, 50, 1, f, trace);
    EXPECT_EQ(trace.best_so_far()[0], 0.0) << pagmo_algorithm_name(algo);
    EXPECT_EQ(r.evaluations, 500U);
  }
}

TEST(PagmoOptimiser, names_parse) {
  for (const auto algo : kAll) EXPECT_EQ(parse_pagmo_algorithm(pagmo_algorithm_name(algo)), algo);
  EXPECT_FALSE(parse_pagmo_algorithm("thesis").has_value());
}

}  // namespace
}  // namespace poise::ga
