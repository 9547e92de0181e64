#include "tools/ga/plot_command.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/ga/fitness_plot.hpp"

namespace poise::ga {

std::string plot_usage() {
  return "usage: poise-ga plot --out PLOT.svg [--title T] [LABEL=]TRACES.json ...\n";
}

PlotOptions parse_plot_options(const std::vector<std::string>& args) {
  const CliArgs a(args, {.valued = {"--out", "--title"}, .positionals = true});
  PlotOptions o;
  if (a.help()) {
    o.help = true;
    return o;
  }
  o.out_path = a.required("--out");
  o.title = a.str("--title", o.title);
  for (const std::string& arg : a.positionals()) {
    const std::size_t eq = arg.find('=');
    const std::string path = eq == std::string::npos ? arg : arg.substr(eq + 1);
    const std::string label =
        eq == std::string::npos ? std::filesystem::path(arg).stem().string() : arg.substr(0, eq);
    o.inputs.emplace_back(label, path);
  }
  if (o.inputs.empty()) throw ConfigError("command line", "TRACES.json", "give at least one");
  return o;
}

int run_plot(const PlotOptions& o) {
  std::vector<FitnessSeries> series;
  for (const auto& [label, path] : o.inputs) {
    try {
      for (FitnessSeries& s : read_fitness_series(path, label)) series.push_back(std::move(s));
    } catch (const std::runtime_error& e) {
      throw ConfigError(path, "(file)", e.what());
    }
  }
  const std::string svg = fitness_plot_svg(series, o.title);
  std::ofstream f(o.out_path);
  if (!f) throw ConfigError(o.out_path, "--out", "cannot open for writing");
  f << svg;
  if (!f) throw std::runtime_error(o.out_path + ": write failed");
  std::cout << "poise-ga plot: " << series.size() << " series in " << o.out_path << "\n";
  return kExitOk;
}

}  // namespace poise::ga
