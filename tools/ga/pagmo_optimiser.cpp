#include "tools/ga/pagmo_optimiser.hpp"

#include <algorithm>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include "tools/ga/rng.hpp"

namespace poise::ga {

namespace {

// pagmo copies its problem; the copies share the Problem, the trace and the evaluation counter
// through these pointers, so every evaluation pagmo makes is counted once, in order.
struct PagmoAdapter {
  Problem* problem = nullptr;
  ConvergenceTrace* trace = nullptr;
  std::uint64_t* next_eval_id = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const double f = problem->evaluate(x, (*next_eval_id)++, 0);
    trace->add(f, x);
    return {f};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const Eigen::VectorXd& lo = problem->lower();
    const Eigen::VectorXd& hi = problem->upper();
    return {pagmo::vector_double(lo.data(), lo.data() + lo.size()),
            pagmo::vector_double(hi.data(), hi.data() + hi.size())};
  }
  std::string get_name() const { return problem ? problem->name() : "poise_ga problem"; }
};

unsigned derived_seed(std::uint64_t seed, std::uint64_t salt) {
  return static_cast<unsigned>(mix64(seed * 2 + salt) & 0xffffffffULL);
}

// One evolve() of `gen` generations. Tolerance-based stops are disabled (0) so that every
// algorithm uses the whole budget; CMA-ES and PSO keep their adapted state between calls.
pagmo::algorithm make_algorithm(PagmoAlgorithm algo, unsigned gen, unsigned seed, double sigma0) {
  switch (algo) {
    case PagmoAlgorithm::kCmaes:
      return pagmo::algorithm(
          pagmo::cmaes(gen, -1, -1, -1, -1, sigma0, 0.0, 0.0, true, true, seed));
    case PagmoAlgorithm::kSga:
      return pagmo::algorithm(pagmo::sga(gen, 0.90, 1.0, 0.02, 1.0, 2u, "exponential", "polynomial",
                                         "tournament", seed));
    case PagmoAlgorithm::kDe:
      return pagmo::algorithm(pagmo::de(gen, 0.8, 0.9, 2u, 0.0, 0.0, seed));
    case PagmoAlgorithm::kPso:
      return pagmo::algorithm(pagmo::pso(gen, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed));
  }
  return pagmo::algorithm();
}

}  // namespace

std::optional<PagmoAlgorithm> parse_pagmo_algorithm(std::string_view name) {
  if (name == "cmaes") return PagmoAlgorithm::kCmaes;
  if (name == "sga") return PagmoAlgorithm::kSga;
  if (name == "de") return PagmoAlgorithm::kDe;
  if (name == "pso") return PagmoAlgorithm::kPso;
  return std::nullopt;
}

std::string_view pagmo_algorithm_name(PagmoAlgorithm algo) {
  switch (algo) {
    case PagmoAlgorithm::kCmaes:
      return "cmaes";
    case PagmoAlgorithm::kSga:
      return "sga";
    case PagmoAlgorithm::kDe:
      return "de";
    case PagmoAlgorithm::kPso:
      return "pso";
  }
  return "?";
}

std::string pagmo_algorithm_settings(PagmoAlgorithm algo) {
  switch (algo) {
    case PagmoAlgorithm::kCmaes:
      return "pagmo::cmaes: lambda = population, mean = best of the initial population, "
             "cc/cs/c1/cmu "
             "automatic, sigma0 0.5 of the box width (bench), "
             "ftol 0, xtol 0, memory on, force_bounds on";
    case PagmoAlgorithm::kSga:
      return "pagmo::sga: cr 0.9, exponential crossover, polynomial mutation m 0.02 eta 1, "
             "tournament of 2";
    case PagmoAlgorithm::kDe:
      return "pagmo::de: F 0.8, CR 0.9, variant 2 (rand/1/exp), ftol 0, xtol 0";
    case PagmoAlgorithm::kPso:
      return "pagmo::pso: omega 0.7298, eta1 eta2 2.05, max_vel 0.5, variant 5 (canonical "
             "constriction), lbest ring of 4, memory on";
  }
  return "?";
}

OptimiseResult run_pagmo(PagmoAlgorithm algo, std::size_t population, std::uint64_t seed,
                         Problem& problem, ConvergenceTrace& trace, double cmaes_sigma0,
                         std::size_t initial_sample) {
  problem.prepare(1);
  std::uint64_t next_eval_id = 0;
  PagmoAdapter adapter{&problem, &trace, &next_eval_id};
  pagmo::problem prob(adapter);
  const std::vector<double> guess = problem.initial_guess();
  // Without a guess, pagmo's own random population; with one, the guess then random members.
  pagmo::population pop(prob, guess.empty() ? population : 0U, derived_seed(seed, 0));
  if (!guess.empty()) {
    pop.push_back(guess);
    while (pop.size() < population) pop.push_back(pop.random_decision_vector());
  }
  if (initial_sample > population) {
    // Evaluate the rest of the sample, then keep the best `population` (stable: ties keep the
    // order of evaluation) without evaluating them again.
    pagmo::population wide = pop;
    while (wide.size() < initial_sample) wide.push_back(wide.random_decision_vector());
    std::vector<std::size_t> order(wide.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto& f = wide.get_f();
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return f[a][0] < f[b][0]; });
    pop = pagmo::population(prob, 0U, derived_seed(seed, 0));
    for (std::size_t k = 0; k < population; ++k) {
      pop.push_back(wide.get_x()[order[k]], wide.get_f()[order[k]]);
    }
  }
  const auto per_gen = static_cast<std::uint64_t>(population);
  const unsigned gen =
      static_cast<unsigned>((trace.remaining() + per_gen - 1) / per_gen) + 1U;  // + 1: slack
  pagmo::algorithm algorithm = make_algorithm(algo, gen, derived_seed(seed, 1), cmaes_sigma0);
  // An algorithm that stops early (none should, with tolerances 0) is called again; one that
  // makes no evaluation in a call is not.
  for (int call = 0; call < 100 && !trace.full(); ++call) {
    const std::uint64_t before = trace.offered();
    pop = algorithm.evolve(pop);
    if (trace.offered() == before) break;
  }
  OptimiseResult result;
  result.best_f = trace.best();
  result.best_x = trace.best_x();
  result.evaluations = trace.evaluations();
  return result;
}

}  // namespace poise::ga
