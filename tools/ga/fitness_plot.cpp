#include "tools/ga/fitness_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace poise::ga {

namespace {

constexpr double kW = 720, kH = 440;                                // the picture
constexpr double kLeft = 70, kRight = 20, kTop = 40, kBottom = 50;  // the plot area's margins
constexpr const char* kColours[] = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e",
                                    "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string escape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

}  // namespace

std::string fitness_plot_svg(const std::vector<FitnessSeries>& series, const std::string& title) {
  double x_max = 0, y_min = INFINITY, y_max = -INFINITY;
  for (const FitnessSeries& s : series) {
    if (s.evaluations.size() != s.best.size()) {
      throw std::invalid_argument("fitness plot: a series' evaluations and values differ");
    }
    for (std::size_t i = 0; i < s.best.size(); ++i) {
      if (!std::isfinite(s.best[i])) continue;
      x_max = std::max(x_max, s.evaluations[i]);
      y_min = std::min(y_min, s.best[i]);
      y_max = std::max(y_max, s.best[i]);
    }
  }
  if (!(x_max > 0) || !std::isfinite(y_min)) {
    throw std::invalid_argument("fitness plot: nothing to draw");
  }
  const bool log_y = y_min > 0 && y_max / y_min > 10;
  const auto ty = [&](double v) { return log_y ? std::log10(v) : v; };
  double lo = ty(y_min), hi = ty(y_max);
  if (hi - lo < 1e-12) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  const auto px = [&](double x) { return kLeft + pw * x / x_max; };
  const auto py = [&](double y) { return kTop + ph * (1.0 - (ty(y) - lo) / (hi - lo)); };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << kW / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">"
    << escape(title) << "</text>\n"
    << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  // Ticks: five on x; on y five, or the decades of a log axis.
  for (int k = 0; k <= 5; ++k) {
    const double x = x_max * k / 5.0;
    o << "<line x1=\"" << px(x) << "\" y1=\"" << kTop + ph << "\" x2=\"" << px(x) << "\" y2=\""
      << kTop + ph + 5 << "\" stroke=\"black\"/><text x=\"" << px(x) << "\" y=\"" << kTop + ph + 18
      << "\" text-anchor=\"middle\">" << fmt(x) << "</text>\n";
  }
  std::vector<double> yticks;
  if (log_y) {
    for (double d = std::ceil(lo); d <= hi; d += 1) yticks.push_back(std::pow(10.0, d));
  }
  if (yticks.size() < 2) {
    yticks.clear();
    for (int k = 0; k <= 5; ++k) {
      const double t = lo + (hi - lo) * k / 5.0;
      yticks.push_back(log_y ? std::pow(10.0, t) : t);
    }
  }
  for (const double y : yticks) {
    o << "<line x1=\"" << kLeft - 5 << "\" y1=\"" << py(y) << "\" x2=\"" << kLeft + pw << "\" y2=\""
      << py(y) << "\" stroke=\"#dddddd\"/><text x=\"" << kLeft - 8 << "\" y=\"" << py(y) + 4
      << "\" text-anchor=\"end\">" << fmt(y) << "</text>\n";
  }
  o << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kH - 12
    << "\" text-anchor=\"middle\">simulator evaluations</text>\n"
    << "<text x=\"16\" y=\"" << kTop + ph / 2
    << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << kTop + ph / 2
    << ")\">best objective" << (log_y ? " (log)" : "") << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const FitnessSeries& s = series[k];
    const char* colour = kColours[k % std::size(kColours)];
    o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\" points=\"";
    for (std::size_t i = 0; i < s.best.size(); ++i) {
      if (std::isfinite(s.best[i])) o << px(s.evaluations[i]) << "," << py(s.best[i]) << " ";
    }
    const double ly = kTop + 16 + 16.0 * static_cast<double>(k);
    o << "\"/>\n<line x1=\"" << kLeft + pw - 200 << "\" y1=\"" << ly - 4 << "\" x2=\""
      << kLeft + pw - 180 << "\" y2=\"" << ly - 4 << "\" stroke=\"" << colour
      << "\" stroke-width=\"2\"/><text x=\"" << kLeft + pw - 175 << "\" y=\"" << ly << "\">"
      << escape(s.label) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::vector<FitnessSeries> read_fitness_series(const std::string& path, const std::string& label) {
  nlohmann::json j;
  try {
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open");
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  std::vector<FitnessSeries> out;
  const auto value = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
  if (j.value("command", "") == "poses") {
    for (const nlohmann::json& c : j.at("cells")) {
      FitnessSeries s{label + " " + c.at("name").get<std::string>(), {}, {}};
      const nlohmann::json& b = c.at("best_so_far");
      for (std::size_t i = 0; i < b.size(); ++i) {
        s.evaluations.push_back(static_cast<double>(i + 1));
        s.best.push_back(value(b[i]));
      }
      out.push_back(std::move(s));
    }
  } else if (j.value("command", "") == "bench") {
    FitnessSeries s{label, {}, {}};
    const nlohmann::json& e = j.at("series").at("evaluations");
    const nlohmann::json& m = j.at("series").at("mean");
    for (std::size_t i = 0; i < e.size() && i < m.size(); ++i) {
      s.evaluations.push_back(value(e[i]));
      s.best.push_back(value(m[i]));
    }
    out.push_back(std::move(s));
  } else {
    throw std::runtime_error(path + ": not a poise-ga poses or bench --json file");
  }
  return out;
}

}  // namespace poise::ga
