#include "tools/ga/plot_command.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "rt/config_error.hpp"
#include "tools/ga/fitness_plot.hpp"

namespace poise::ga {

std::string plot_usage() {
  return "usage: poise-ga plot --out PLOT.svg [--title T] [LABEL=]TRACES.json ...\n";
}

PlotOptions parse_plot_options(const std::vector<std::string>& args) {
  PlotOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--out" || a == "--title") {
      if (i + 1 >= args.size()) throw ConfigError("command line", a, "needs a value");
      (a == "--out" ? o.out_path : o.title) = args[++i];
    } else if (a.rfind("--", 0) == 0) {
      throw ConfigError("command line", a, "unknown flag");
    } else {
      const std::size_t eq = a.find('=');
      const std::string path = eq == std::string::npos ? a : a.substr(eq + 1);
      const std::string label =
          eq == std::string::npos ? std::filesystem::path(a).stem().string() : a.substr(0, eq);
      o.inputs.emplace_back(label, path);
    }
  }
  if (o.out_path.empty()) throw ConfigError("command line", "--out", "is required");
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
