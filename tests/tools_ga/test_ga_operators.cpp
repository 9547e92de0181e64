#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "tools/ga/ga_operators.hpp"

namespace poise::ga {
namespace {

TEST(GaOperators, decode_maps_all_zeros_to_lower_all_ones_to_upper_msb_first) {
  BitMatrix pop = BitMatrix::Zero(3, 20);  // 2 parameters x 10 bits
  pop.row(1).setOnes();
  pop(2, 0) = 1;   // parameter 0: 1000000000 = 512
  pop(2, 19) = 1;  // parameter 1: 0000000001 = 1
  const Eigen::Vector2d lo(-100.0, 0.0), hi(100.0, 10.0);
  Eigen::MatrixXd X;
  decode(pop, 10, lo, hi, X);
  ASSERT_EQ(X.rows(), 2);
  ASSERT_EQ(X.cols(), 3);
  EXPECT_EQ(X.col(0), lo);
  EXPECT_EQ(X.col(1), hi);
  EXPECT_DOUBLE_EQ(X(0, 2), -100.0 + 200.0 * 512.0 / 1023.0);
  EXPECT_DOUBLE_EQ(X(1, 2), 10.0 / 1023.0);
}

TEST(GaOperators, encode_gives_the_nearest_grid_point_and_decodes_back) {
  const Eigen::Vector3d lo(-1.0, 0.0, -30.0), hi(1.0, 2.0, 30.0);
  const Eigen::Vector3d x(0.3, 2.5, -29.99);  // the second is outside: clamped to the bound
  BitMatrix pop = BitMatrix::Zero(2, 30);
  encode(x, 10, lo, hi, pop, 1);
  Eigen::MatrixXd X;
  decode(pop, 10, lo, hi, X);
  EXPECT_NEAR(X(0, 1), 0.3, 1.0 / 1023.0);
  EXPECT_EQ(X(1, 1), 2.0);
  EXPECT_NEAR(X(2, 1), -29.99, 30.0 / 1023.0);
  EXPECT_EQ(X.col(0), lo);  // the other row untouched
}

TEST(GaOperators, selection_fitness_is_one_minus_normalised_objective) {
  const Eigen::VectorXd f = (Eigen::VectorXd(4) << 3.0, 1.0, 5.0, 2.0).finished();
  const Eigen::VectorXd s = selection_fitness(f);
  EXPECT_DOUBLE_EQ(s(1), 1.0);  // best
  EXPECT_DOUBLE_EQ(s(2), 0.0);  // worst
  EXPECT_DOUBLE_EQ(s(0), 0.5);
  EXPECT_DOUBLE_EQ(s(3), 0.75);
  EXPECT_EQ(selection_fitness(Eigen::VectorXd::Constant(3, 2.0)), Eigen::VectorXd::Ones(3));
  const Eigen::VectorXd with_nan = (Eigen::VectorXd(3) << 1.0, NAN, 2.0).finished();
  EXPECT_EQ(selection_fitness(with_nan)(1), 0.0);
}

TEST(GaOperators, roulette_mask_rows_are_one_hot_at_first_cumulative_above_r) {
  const Eigen::VectorXd c = (Eigen::VectorXd(4) << 0.1, 0.4, 0.4, 1.0).finished();
  const Eigen::VectorXd r = (Eigen::VectorXd(5) << 0.0, 0.1, 0.39, 0.4, 0.999).finished();
  const Eigen::MatrixXd S = roulette_mask(c, r);
  ASSERT_EQ(S.rows(), 5);
  ASSERT_EQ(S.cols(), 4);
  for (Eigen::Index k = 0; k < S.rows(); ++k) {
    EXPECT_EQ(S.row(k).sum(), 1.0);
    EXPECT_EQ(S.row(k).minCoeff(), 0.0);
  }
  const std::vector<Eigen::Index> idx = mask_to_indices(S);
  EXPECT_EQ(idx, (std::vector<Eigen::Index>{0, 1, 1, 3, 3}));  // index 2 has probability 0
}

TEST(GaOperators, roulette_favours_the_fitter_in_proportion_and_never_picks_the_worst) {
  const Eigen::VectorXd f = (Eigen::VectorXd(5) << 1.0, 2.0, 3.0, 4.0, 5.0).finished();
  // s = 1, .75, .5, .25, 0  ->  p = .4, .3, .2, .1, 0
  const Eigen::VectorXd c = cumulative_probability(selection_fitness(f));
  Rng rng(7);
  const int n = 50000;
  Eigen::VectorXd r(n);
  for (int k = 0; k < n; ++k) r(k) = rng.uniform01();
  std::vector<int> hits(5, 0);
  for (const auto j : mask_to_indices(roulette_mask(c, r))) ++hits[static_cast<std::size_t>(j)];
  const double p[] = {0.4, 0.3, 0.2, 0.1, 0.0};
  for (std::size_t j = 0; j < 5; ++j) {
    const double sd = std::sqrt(n * p[j] * (1 - p[j]));
    EXPECT_NEAR(hits[j], n * p[j], 5 * sd + 1e-9) << "candidate " << j;
  }
  EXPECT_EQ(hits[4], 0);
  EXPECT_GT(hits[0], hits[1]);
  EXPECT_GT(hits[1], hits[2]);
  EXPECT_GT(hits[2], hits[3]);
}

TEST(GaOperators, crossover_mask_is_one_contiguous_run_per_parameter) {
  Rng rng(3);
  const std::size_t params = 10, bits = 12;
  std::size_t nonempty = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const BitMatrix m = crossover_mask(params, bits, rng);
    ASSERT_EQ(m.cols(), static_cast<Eigen::Index>(params * bits));
    for (std::size_t i = 0; i < params; ++i) {
      int rises = 0, falls = 0;
      std::uint8_t prev = 0;
      for (std::size_t b = 0; b < bits; ++b) {
        const std::uint8_t v = m(0, static_cast<Eigen::Index>(i * bits + b));
        rises += (v == 1 && prev == 0);
        falls += (v == 0 && prev == 1);
        prev = v;
      }
      EXPECT_LE(rises, 1);
      EXPECT_LE(falls, 1);
      nonempty += static_cast<std::size_t>(rises);
    }
  }
  EXPECT_GT(nonempty, 200U * params / 2);  // most parameters do exchange bits
}

TEST(GaOperators, crossover_keeps_each_parents_bits_outside_the_two_points) {
  Rng rng(11);
  const std::size_t params = 6, bits = 10;
  const auto len = static_cast<Eigen::Index>(params * bits);
  for (int trial = 0; trial < 100; ++trial) {
    BitMatrix a(1, len), b(1, len), ca, cb;
    random_bits(a, rng);
    random_bits(b, rng);
    const BitMatrix m = crossover_mask(params, bits, rng);
    crossover(a, b, m, ca, cb);
    for (Eigen::Index k = 0; k < len; ++k) {
      if (m(0, k) == 0) {
        EXPECT_EQ(ca(0, k), a(0, k));
        EXPECT_EQ(cb(0, k), b(0, k));
      } else {
        EXPECT_EQ(ca(0, k), b(0, k));
        EXPECT_EQ(cb(0, k), a(0, k));
      }
    }
  }
}

TEST(GaOperators, mutation_flips_bits_at_the_configured_rate) {
  Rng rng(5);
  BitMatrix pop(200, 500);
  random_bits(pop, rng);
  const BitMatrix before = pop;
  const std::size_t flipped = mutate(pop, 0.15, rng);
  const auto changed = static_cast<std::size_t>((pop != before).count());
  EXPECT_EQ(flipped, changed);
  const double n = 200.0 * 500.0;
  const double sd = std::sqrt(n * 0.15 * 0.85);
  EXPECT_NEAR(static_cast<double>(flipped), 0.15 * n, 5 * sd);
  EXPECT_EQ(mutate(pop, 0.0, rng), 0U);
}

TEST(GaOperators, survivors_keep_the_best_quarter_and_the_worst_and_draw_the_rest) {
  Rng rng(9);
  const std::size_t n = 50;
  Eigen::VectorXd pool(100);
  for (Eigen::Index j = 0; j < 100; ++j) pool(j) = std::sin(static_cast<double>(j) * 1.7) * 50.0;
  std::vector<Eigen::Index> order(100);
  for (Eigen::Index j = 0; j < 100; ++j) order[static_cast<std::size_t>(j)] = j;
  std::sort(order.begin(), order.end(), [&](auto x, auto y) { return pool(x) < pool(y); });
  std::set<Eigen::Index> middle_seen;
  for (int trial = 0; trial < 30; ++trial) {
    const auto s = select_survivors(pool, n, 13, 1, rng);
    ASSERT_EQ(s.size(), n);
    const std::set<Eigen::Index> unique(s.begin(), s.end());
    EXPECT_EQ(unique.size(), n);
    for (std::size_t k = 0; k < 13; ++k) EXPECT_TRUE(unique.count(order[k])) << "best " << k;
    EXPECT_TRUE(unique.count(order[99]));
    for (std::size_t k = 14; k < n; ++k) middle_seen.insert(s[k]);
  }
  // The drawn part is random over the whole middle of the ranking, not its top.
  EXPECT_GT(middle_seen.size(), 80U);
}

}  // namespace
}  // namespace poise::ga
