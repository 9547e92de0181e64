#include "tools/svg/svg_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "rt/config_error.hpp"

namespace poise::svg {
namespace {

const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#000000"};
constexpr int kColourCount = 11;
constexpr int kW = 860, kH = 200, kX = 70, kGap = 60, kTop = 50;

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '\'')
      o += "&apos;";
    else
      o += c;
  }
  return o;
}

// A readable tick step for a range: 1, 2 or 5 times a power of ten, about 4 ticks.
double tick_step(double span) {
  const double raw = span / 4.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

void draw_panel(std::ostringstream& os, const Figure& f, const Panel& p, int y_off) {
  double lo = p.include_zero ? 0.0 : HUGE_VAL, hi = p.include_zero ? 0.0 : -HUGE_VAL;
  for (const Series& s : p.series) {
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (s.t[i] < f.t0 || s.t[i] > f.t1 || !std::isfinite(s.v[i])) continue;
      lo = std::min(lo, s.v[i]);
      hi = std::max(hi, s.v[i]);
    }
  }
  if (!p.y_names.empty()) lo = 0, hi = static_cast<double>(p.y_names.size() - 1);
  if (!(hi > lo)) hi = lo + 1.0;
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  const double span_t = f.t1 > f.t0 ? f.t1 - f.t0 : 1.0;
  auto X = [&](double t) { return kX + (t - f.t0) / span_t * kW; };
  auto Y = [&](double v) { return y_off + kH - (v - lo) / (hi - lo) * kH; };
  char b[512];
  std::snprintf(b, sizeof b,
                "<rect x='%d' y='%d' width='%d' height='%d' fill='none' stroke='#444'/>\n"
                "<text x='%d' y='%d' font-size='13' font-weight='bold'>%s</text>\n"
                "<text x='12' y='%d' font-size='11' transform='rotate(-90 12 %d)'>%s</text>\n",
                kX, y_off, kW, kH, kX, y_off - 6, escape(p.title).c_str(), y_off + kH / 2 + 40,
                y_off + kH / 2, escape(p.y_label).c_str());
  os << b;
  if (!p.y_names.empty()) {
    for (std::size_t k = 0; k < p.y_names.size(); ++k) {
      const double y = Y(static_cast<double>(k));
      std::snprintf(b, sizeof b,
                    "<line x1='%d' x2='%d' y1='%.1f' y2='%.1f' stroke='#ddd'/>"
                    "<text x='%d' y='%.1f' font-size='10' text-anchor='end'>%s</text>\n",
                    kX, kX + kW, y, y, kX - 4, y + 3, escape(p.y_names[k]).c_str());
      os << b;
    }
  } else {
    const double step = tick_step(hi - lo);
    for (double v = std::ceil(lo / step) * step; v <= hi; v += step) {
      std::snprintf(b, sizeof b,
                    "<line x1='%d' x2='%d' y1='%.1f' y2='%.1f' stroke='#ddd'/>"
                    "<text x='%d' y='%.1f' font-size='10' text-anchor='end'>%g</text>\n",
                    kX, kX + kW, Y(v), Y(v), kX - 4, Y(v) + 3, std::abs(v) < step * 1e-6 ? 0 : v);
      os << b;
    }
  }
  const double tstep = tick_step(span_t * 4.0 / 10.0);
  for (double t = std::ceil(f.t0 / tstep) * tstep; t <= f.t1 + 1e-12; t += tstep) {
    std::snprintf(b, sizeof b,
                  "<text x='%.1f' y='%d' font-size='10' text-anchor='middle'>%g</text>\n", X(t),
                  y_off + kH + 13, std::abs(t) < tstep * 1e-6 ? 0 : t);
    os << b;
  }
  for (const Marker& m : f.markers) {
    if (m.t < f.t0 || m.t > f.t1) continue;
    std::snprintf(
        b, sizeof b,
        "<line x1='%.1f' x2='%.1f' y1='%d' y2='%d' stroke='#c00' stroke-dasharray='4 3'/>\n",
        X(m.t), X(m.t), y_off, y_off + kH);
    os << b;
  }
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const Series& s = p.series[k];
    const char* colour = kColours[k % kColourCount];
    if (s.points) {
      for (std::size_t i = 0; i < s.t.size(); ++i) {
        if (s.t[i] < f.t0 || s.t[i] > f.t1 || !std::isfinite(s.v[i])) continue;
        std::snprintf(b, sizeof b, "<circle cx='%.1f' cy='%.1f' r='3.5' fill='%s'/>\n", X(s.t[i]),
                      Y(s.v[i]), colour);
        os << b;
      }
      std::snprintf(b, sizeof b, "<text x='%d' y='%d' font-size='11' fill='%s'>%s</text>\n",
                    kX + kW + 8, y_off + 12 + 14 * static_cast<int>(k), colour,
                    escape(s.name).c_str());
      os << b;
      continue;
    }
    os << "<polyline fill='none' stroke-width='1.2' stroke='" << colour << "' points='";
    // Per pixel column the first, minimum, maximum and last point, in time order.
    int column = -1;
    std::size_t first = 0, mn = 0, mx = 0, last = 0;
    double prev_y = 0;
    bool have_prev = false;
    auto emit = [&](std::size_t i) {
      const double x = X(s.t[i]), y = Y(s.v[i]);
      if (s.step && have_prev) {
        std::snprintf(b, sizeof b, "%.1f,%.1f ", x, prev_y);
        os << b;
      }
      std::snprintf(b, sizeof b, "%.1f,%.1f ", x, y);
      os << b;
      prev_y = y;
      have_prev = true;
    };
    auto flush = [&] {
      if (column < 0) return;
      std::vector<std::size_t> idx = {first, mn, mx, last};
      std::sort(idx.begin(), idx.end());
      idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
      for (std::size_t i : idx) emit(i);
    };
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (s.t[i] < f.t0 || s.t[i] > f.t1 || !std::isfinite(s.v[i])) continue;
      const int c = static_cast<int>(X(s.t[i]));
      if (c != column) {
        flush();
        column = c;
        first = mn = mx = last = i;
      } else {
        if (s.v[i] < s.v[mn]) mn = i;
        if (s.v[i] > s.v[mx]) mx = i;
        last = i;
      }
    }
    flush();
    os << "'/>\n";
    std::snprintf(b, sizeof b, "<text x='%d' y='%d' font-size='11' fill='%s'>%s</text>\n",
                  kX + kW + 8, y_off + 12 + 14 * static_cast<int>(k), colour,
                  escape(s.name).c_str());
    os << b;
  }
}

}  // namespace

std::string render(const Figure& f) {
  const int n = static_cast<int>(f.panels.size());
  const int height = kTop + n * (kH + kGap) + 10;
  std::ostringstream os;
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='1000' height='" << height
     << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n"
     << "<text x='70' y='22' font-size='15'>" << escape(f.title) << "</text>\n";
  for (int i = 0; i < n; ++i)
    draw_panel(os, f, f.panels[static_cast<std::size_t>(i)], kTop + i * (kH + kGap));
  // Marker labels once, above the first panel.
  if (n > 0) {
    const double span_t = f.t1 > f.t0 ? f.t1 - f.t0 : 1.0;
    for (const Marker& m : f.markers) {
      if (m.label.empty() || m.t < f.t0 || m.t > f.t1) continue;
      char b[256];
      std::snprintf(b, sizeof b, "<text x='%.1f' y='%d' font-size='9' fill='#c00'>%s</text>\n",
                    kX + (m.t - f.t0) / span_t * kW + 2, kTop + 10, escape(m.label).c_str());
      os << b;
    }
  }
  os << "<text x='" << kX + kW / 2 << "' y='" << height - 2
     << "' font-size='11' text-anchor='middle'>" << escape(f.x_label) << "</text>\n</svg>\n";
  return os.str();
}

void write(const std::string& path, const Figure& f, const std::string& field) {
  std::ofstream out(path);
  if (!out) throw ConfigError(path, field, "cannot write");
  out << render(f);
  if (!out) throw ConfigError(path, field, "cannot write");
}

}  // namespace poise::svg
