#include <gtest/gtest.h>

#include <stdexcept>

#include "tools/ga/fitness_plot.hpp"

namespace poise::ga {
namespace {

TEST(FitnessPlot, draws_one_polyline_per_series_with_its_label_and_a_log_axis_for_wide_ranges) {
  const std::vector<FitnessSeries> s = {{"thesis", {1, 2, 3, 4}, {2.4, 0.2, 0.2, 0.1}},
                                        {"cmaes <10>", {1, 2}, {2.4, 0.05}}};
  const std::string svg = fitness_plot_svg(s, "t");
  std::size_t lines = 0;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos;
       p = svg.find("<polyline", p + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 2U);
  EXPECT_NE(svg.find(">thesis<"), std::string::npos);
  EXPECT_NE(svg.find("cmaes &lt;10&gt;"), std::string::npos);  // escaped
  EXPECT_NE(svg.find("best objective (log)"), std::string::npos);
  const std::string linear = fitness_plot_svg({{"a", {1, 2}, {2.0, 1.0}}}, "t");
  EXPECT_EQ(linear.find("(log)"), std::string::npos);
}

TEST(FitnessPlot, nothing_to_draw_is_an_error) {
  EXPECT_THROW(fitness_plot_svg({}, "t"), std::invalid_argument);
  EXPECT_THROW(fitness_plot_svg({{"a", {1}, {1, 2}}}, "t"), std::invalid_argument);
}

}  // namespace
}  // namespace poise::ga
