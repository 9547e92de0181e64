#pragma once
// The thesis's binary-coded GA (§10, docs/method.md §11), generation by generation:
//   1. selection fitness s = 1 - normalised objective (ga_operators.hpp) over the population,
//      cumulative probabilities, and n parents by roulette with masks;
//   2. parents paired in order (1st with 2nd, ...), each pair gives two children by two-point
//      crossover drawn per parameter;
//   3. every child bit flipped with probability mutation_rate;
//   4. the children evaluated as one batch (in parallel, by the BatchEvaluator);
//   5. survivors from parents + children: the best ceil(best_kept * n), the worst
//      ceil(worst_kept * n), the rest drawn at random from the remaining pool.
// The initial population is uniformly random bits, its first member replaced by the problem's
// initial guess (nearest grid point) if it has one. The run stops when the trace's evaluation
// budget is used up; the last generation evaluates only the children that fit in it.

#include <cstdint>

#include "tools/ga/batch_evaluator.hpp"
#include "tools/ga/convergence_trace.hpp"
#include "tools/ga/problem.hpp"

namespace poise::ga {

struct ThesisGaConfig {
  std::size_t population = 50;          // thesis Table 10.1
  std::size_t bits_per_parameter = 10;  // the thesis's crossover-mask figure (Fig. 10.8)
  double mutation_rate = 0.15;          // per bit, thesis Table 10.1
  double best_kept = 0.25;              // §10: top 25 % preserved
  double worst_kept = 0.01;             // §10: bottom 1 % preserved
};

struct OptimiseResult {
  double best_f = 0.0;
  Eigen::VectorXd best_x;
  std::uint64_t evaluations = 0;
  std::size_t generations = 0;
};

// Throws std::invalid_argument on a bad configuration (population < 2, bits outside 1..52,
// rates outside [0, 1]). Calls problem.prepare(evaluator.workers()).
OptimiseResult run_thesis_ga(const ThesisGaConfig& config, std::uint64_t seed, Problem& problem,
                             BatchEvaluator& evaluator, ConvergenceTrace& trace);

}  // namespace poise::ga
