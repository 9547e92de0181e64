#pragma once
// The plot of best objective against evaluations (the optimisers' convergence) as SVG, drawn
// by hand (no plotting library): one line per series, a log-scale y axis when all values are
// positive and span more than a factor of 10, a legend. Not RT.

#include <string>
#include <vector>

namespace poise::ga {

struct FitnessSeries {
  std::string label;
  std::vector<double> evaluations;  // increasing
  std::vector<double> best;         // the best objective after that many evaluations
};

// Throws std::invalid_argument when there is nothing to draw.
std::string fitness_plot_svg(const std::vector<FitnessSeries>& series, const std::string& title);

// The series of a `poise-ga poses --json` file (one per cell, every evaluation, labelled
// "LABEL cell") or of a `poise-ga bench --json` file (the mean over the seeds at its series
// points, labelled LABEL). Throws std::runtime_error.
std::vector<FitnessSeries> read_fitness_series(const std::string& json_path,
                                               const std::string& label);

}  // namespace poise::ga
