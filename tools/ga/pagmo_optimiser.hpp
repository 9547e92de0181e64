#pragma once
// pagmo2's optimisers (Debian libpagmo-dev 2.18) on a poise_ga Problem, at the same evaluation
// budget and with the same trace as the thesis GA. pagmo's cmaes, sga, de and pso evaluate one
// candidate at a time inside evolve() (they take no batch evaluator), so they run serially;
// under MPI every rank runs the same serial computation.

#include <cstdint>
#include <optional>
#include <string_view>

#include "tools/ga/convergence_trace.hpp"
#include "tools/ga/problem.hpp"
#include "tools/ga/thesis_ga.hpp"

namespace poise::ga {

enum class PagmoAlgorithm { kCmaes, kSga, kDe, kPso };

std::optional<PagmoAlgorithm> parse_pagmo_algorithm(std::string_view name);  // cmaes sga de pso
std::string_view pagmo_algorithm_name(PagmoAlgorithm algo);
// The settings used, for the report: pagmo's defaults except where stated in the .cpp.
std::string pagmo_algorithm_settings(PagmoAlgorithm algo);

// Population `population` (50, as the thesis GA), seeds derived from `seed`; the problem's
// initial guess, if any, is its first member. Runs generations
// until the trace's budget is used; the evaluations a generation makes past it are not counted.
// cmaes_sigma0: CMA-ES's initial step as a fraction of each parameter's box width (pagmo scales
// it by the width); 0.5 is pagmo's default, a pose search near standing wants less.
// initial_sample: how many candidates (the guess, then random ones) are evaluated before the
// algorithm starts, all counted in the budget; its first population is the best `population`
// of them (a wide look before a narrow search). 0 or less than population: population.
OptimiseResult run_pagmo(PagmoAlgorithm algo, std::size_t population, std::uint64_t seed,
                         Problem& problem, ConvergenceTrace& trace, double cmaes_sigma0 = 0.5,
                         std::size_t initial_sample = 0);

}  // namespace poise::ga
