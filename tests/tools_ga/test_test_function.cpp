#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tools/ga/test_function.hpp"

namespace poise::ga {
namespace {

constexpr TestFunctionId kAll[] = {TestFunctionId::kSphere,     TestFunctionId::kSchwefel222,
                                   TestFunctionId::kSchwefel12, TestFunctionId::kRosenbrock,
                                   TestFunctionId::kQuartic,    TestFunctionId::kRastrigin};

TEST(TestFunction, every_function_is_zero_at_its_known_optimum_in_any_dimension) {
  for (const auto id : kAll) {
    for (const std::size_t d : {1U, 2U, 30U, 100U}) {
      const double at = id == TestFunctionId::kRosenbrock ? 1.0 : 0.0;
      const std::vector<double> x(d, at);
      EXPECT_EQ(test_function_value(id, x), 0.0) << test_function_name(id) << " D=" << d;
    }
  }
}

TEST(TestFunction, values_at_all_ones_match_closed_forms) {
  const std::size_t d = 30;
  const std::vector<double> ones(d, 1.0);
  EXPECT_DOUBLE_EQ(test_function_value(TestFunctionId::kSphere, ones), 30.0);
  EXPECT_DOUBLE_EQ(test_function_value(TestFunctionId::kSchwefel222, ones), 31.0);
  EXPECT_DOUBLE_EQ(test_function_value(TestFunctionId::kSchwefel12, ones),
                   30.0 * 31.0 * 61.0 / 6.0);  // sum of i^2
  EXPECT_DOUBLE_EQ(test_function_value(TestFunctionId::kQuartic, ones), 30.0 * 31.0 / 2.0);
  EXPECT_NEAR(test_function_value(TestFunctionId::kRastrigin, ones), 30.0, 1e-9);
  const std::vector<double> zeros(d, 0.0);
  EXPECT_DOUBLE_EQ(test_function_value(TestFunctionId::kRosenbrock, zeros), 29.0);
}

TEST(TestFunction, schwefel222_adds_the_product_and_schwefel12_squares_partial_sums) {
  const std::vector<double> x = {2.0, -3.0};
  EXPECT_DOUBLE_EQ(test_function_value(TestFunctionId::kSchwefel222, x), 5.0 + 6.0);
  EXPECT_DOUBLE_EQ(test_function_value(TestFunctionId::kSchwefel12, x), 4.0 + 1.0);
  EXPECT_DOUBLE_EQ(test_function_value(TestFunctionId::kRosenbrock, x), 100.0 * 49.0 + 1.0);
}

TEST(TestFunction, domains_are_the_standard_boxes) {
  const double h[] = {100.0, 10.0, 100.0, 30.0, 1.28, 5.12};
  for (std::size_t i = 0; i < 6; ++i) {
    const TestFunction f(kAll[i], 3);
    EXPECT_EQ(f.lower(), Eigen::VectorXd::Constant(3, -h[i]));
    EXPECT_EQ(f.upper(), Eigen::VectorXd::Constant(3, h[i]));
  }
}

TEST(TestFunction, names_and_yao_numbers_parse) {
  EXPECT_EQ(parse_test_function("f1"), TestFunctionId::kSphere);
  EXPECT_EQ(parse_test_function("f9"), TestFunctionId::kRastrigin);
  EXPECT_EQ(parse_test_function("rosenbrock"), TestFunctionId::kRosenbrock);
  EXPECT_FALSE(parse_test_function("f4").has_value());
  for (const auto id : kAll) EXPECT_EQ(parse_test_function(test_function_name(id)), id);
}

TEST(TestFunction, quartic_noise_is_uniform_in_0_1_and_fixed_by_eval_id) {
  const TestFunction f(TestFunctionId::kQuartic, 5, 42);
  const std::vector<double> x(5, 0.0);
  double sum = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double v = f.evaluate(x, static_cast<std::uint64_t>(k), 0);
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    sum += v;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.01);  // 5 sigma of the mean of U[0,1) over 20000
  EXPECT_EQ(f.evaluate(x, 7, 0), f.evaluate(x, 7, 1));
  EXPECT_NE(f.evaluate(x, 7, 0), f.evaluate(x, 8, 0));
  const TestFunction g(TestFunctionId::kQuartic, 5, 43);
  EXPECT_NE(f.evaluate(x, 7, 0), g.evaluate(x, 7, 0));
}

TEST(TestFunction, counts_every_evaluation) {
  const TestFunction f(TestFunctionId::kSphere, 2);
  const std::vector<double> x(2, 1.0);
  for (int k = 0; k < 17; ++k) (void)f.evaluate(x, 0, 0);
  EXPECT_EQ(f.evaluations(), 17U);
}

}  // namespace
}  // namespace poise::ga
