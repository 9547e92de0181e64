#pragma once
// A test problem shared by the optimiser tests.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tools/ga/problem.hpp"

namespace poise::ga::test {

// Sphere centred on 3.0 with a guess at the optimum: an optimiser that uses the guess finds
// the optimum with its first evaluation.
class GuessedSphere final : public Problem {
 public:
  std::string name() const override { return "guessed sphere"; }
  std::size_t dimension() const override { return 3; }
  const Eigen::VectorXd& lower() const override { return lo_; }
  const Eigen::VectorXd& upper() const override { return hi_; }
  std::vector<double> initial_guess() const override { return {3.0, 3.0, 3.0}; }
  double evaluate(std::span<const double> x, std::uint64_t, std::size_t) const override {
    double f = 0.0;
    for (double xi : x) f += (xi - 3.0) * (xi - 3.0);
    return f;
  }

 private:
  Eigen::VectorXd lo_ = Eigen::VectorXd::Constant(3, -4.0);
  Eigen::VectorXd hi_ = Eigen::VectorXd::Constant(3, 6.0);
};

}  // namespace poise::ga::test
