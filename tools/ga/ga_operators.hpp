#pragma once
// The thesis GA's operators (§10, docs/method.md §11), each a free function so that each can be
// tested alone. A population is a BitMatrix, one chromosome a row; a chromosome is its parameters'
// codes side by side, `bits` bits each, most significant bit first.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tools/ga/rng.hpp"

namespace poise::ga {

using BitMatrix = Eigen::Array<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Uniformly random bits (p = 1/2 each): the initial population.
void random_bits(BitMatrix& population, Rng& rng);

// Decoding, parameter i of chromosome j: k = the unsigned integer of its `bits` bits (MSB
// first), x = lower_i + (upper_i - lower_i) * k / (2^bits - 1). All zeros decode to the lower
// bound, all ones to the upper. X is parameters x chromosomes (one column a candidate).
void decode(const BitMatrix& population, std::size_t bits, const Eigen::VectorXd& lower,
            const Eigen::VectorXd& upper, Eigen::MatrixXd& X);

// The inverse: row `row` of `population` set to the grid point nearest x (clamped to the box).
void encode(const Eigen::VectorXd& x, std::size_t bits, const Eigen::VectorXd& lower,
            const Eigen::VectorXd& upper, BitMatrix& population, Eigen::Index row);

// The thesis's fitness for minimisation (eq. 10.2, restated): the objectives are normalised
// over the population to [0, 1] and subtracted from one, s_j = 1 - (f_j - f_min) / (f_max -
// f_min), so the best candidate has s = 1 and the worst s = 0. If every objective is equal (or
// the spread is not finite) all s_j = 1. Non-finite objectives get s = 0.
Eigen::VectorXd selection_fitness(const Eigen::VectorXd& objective);

// Cumulative selection probability c_j = sum_{i<=j} s_i / sum_i s_i, with c_{n-1} = 1 exactly.
Eigen::VectorXd cumulative_probability(const Eigen::VectorXd& fitness);

// Roulette by masks, as the thesis's MATLAB did it (Figs. 10.3-10.7): R repeats the random
// numbers r_k along each row, C repeats the cumulative probabilities c_j down each column,
// M = ceil(C - R) is 1 where c_j > r_k, and the selection mask S keeps only the first 1 of
// each row (S = M minus M shifted right by one column). Row k of S is one-hot at the chosen
// parent: the first j with c_j > r_k. r_k in [0, 1). Returns S (k x n).
Eigen::MatrixXd roulette_mask(const Eigen::VectorXd& cumulative, const Eigen::VectorXd& r);
// The chosen parents' indices: S times (0, 1, ..., n-1)^T.
std::vector<Eigen::Index> mask_to_indices(const Eigen::MatrixXd& selection_mask);

// The two-point crossover mask, drawn per parameter: for each parameter two cut points
// u, v uniform in {0, ..., bits}, ones on bits [min(u,v), max(u,v)) of that parameter, zeros
// on its edges (Fig. 10.8). A 1 x (parameters * bits) row.
BitMatrix crossover_mask(std::size_t parameters, std::size_t bits, Rng& rng);

// child_a = parent a outside the mask's ones, parent b inside; child_b the other way round
// (eq. 10.3: C = M.*P2 + (1-M).*P1).
void crossover(const BitMatrix& a, const BitMatrix& b, const BitMatrix& mask, BitMatrix& child_a,
               BitMatrix& child_b);

// Flips each bit independently with probability `rate` (the thesis's 15 %). Returns the
// number of bits flipped.
std::size_t mutate(BitMatrix& population, double rate, Rng& rng);

// Survivors of a generation, as indices into the pool (parents and children together, with
// their objectives): the n_best best and the n_worst worst are kept, the remaining
// n - n_best - n_worst are drawn uniformly without replacement from the rest of the pool.
// Ties are broken by pool index (stable sort), so the result is fixed by the RNG alone.
std::vector<Eigen::Index> select_survivors(const Eigen::VectorXd& pool_objective, std::size_t n,
                                           std::size_t n_best, std::size_t n_worst, Rng& rng);

}  // namespace poise::ga
