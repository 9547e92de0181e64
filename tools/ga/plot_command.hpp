#pragma once
// `poise-ga plot --out PLOT.svg [--title T] [LABEL=]TRACES.json ...`: best objective against
// evaluations from `poise-ga poses --json` / `bench --json` files, as one SVG (fitness_plot).

#include <string>
#include <vector>

namespace poise::ga {

struct PlotOptions {
  bool help = false;  // --help: print the usage, nothing else
  std::string out_path;
  std::string title = "best objective against simulator evaluations";
  std::vector<std::pair<std::string, std::string>> inputs;  // label, path
};

// Throws ConfigError("command line", flag, reason).
PlotOptions parse_plot_options(const std::vector<std::string>& args);
std::string plot_usage();
int run_plot(const PlotOptions& options);

}  // namespace poise::ga
