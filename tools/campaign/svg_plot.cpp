#include "tools/campaign/svg_plot.hpp"

#include <algorithm>
#include <cstdio>

#include "tools/svg/svg_figure.hpp"

namespace poise::campaign {

void write_trial_svg(const std::string& path, const TrialResult& r,
                     const std::vector<std::string>& channel_names) {
  const double t_push = r.spec.t_push_s;
  svg::Figure f;
  f.t0 = t_push - 0.2;
  f.t1 = std::min(t_push + 1.2, r.spec.length_s);
  char title[512];
  std::snprintf(title, sizeof title,
                "R%d push, %.2f N·m about the feet from %.0f°, seed %llu (dashed: push start) — "
                "rules: R%d, lda: R%d, est %.2f N·m",
                r.spec.region, r.true_Nm, r.spec.from_deg,
                static_cast<unsigned long long>(r.spec.seed), r.rule_region, r.lda_region,
                r.est_Nm);
  f.title = title;
  f.markers.push_back({t_push, ""});
  auto series = [&](const std::string& name, auto value) {
    svg::Series s;
    s.name = name;
    for (const SeriesPoint& p : r.series) {
      s.t.push_back(p.t_s);
      s.v.push_back(value(p));
    }
    return s;
  };
  svg::Panel a{"Joint currents over standing (ADC counts, as the board reports them)",
               "counts",
               {},
               {},
               true};
  for (std::size_t c = 0; c < channel_names.size(); ++c) {
    a.series.push_back(series(channel_names[c], [c](const SeriesPoint& p) {
      return c < p.counts_over.size() ? p.counts_over[c] : 0.0;
    }));
  }
  svg::Panel b{"Summed currents over standing: sagittal (LAL RAL LH RH), coronal (LAR RAR LLR RLR)",
               "counts",
               {series("sagittal", [](const SeriesPoint& p) { return p.sagittal_counts; }),
                series("coronal", [](const SeriesPoint& p) { return p.coronal_counts; })},
               {},
               true};
  svg::Panel d{"Current_dif: present sum minus previous sum, per cycle",
               "counts / cycle",
               {series("sagittal", [](const SeriesPoint& p) { return p.sagittal_dif; }),
                series("coronal", [](const SeriesPoint& p) { return p.coronal_dif; })},
               {},
               true};
  f.panels = {a, b, d};
  svg::write(path, f, "--plots");
}

}  // namespace poise::campaign
