#include "tools/campaign/impulse_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "rt/config_error.hpp"
#include "tools/campaign/campaign_runner.hpp"
#include "tools/campaign/controllers.hpp"
#include "tools/svg/svg_figure.hpp"

namespace poise::campaign {

namespace {

constexpr double kPi = 3.141592653589793;

bool coronal_region(int region) { return region == 9 || region == 10; }

uint64_t mix(uint64_t x) {  // splitmix64: one seed per (region, direction, step)
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

TrialSpec sweep_spec(const CampaignConfig& cfg, const SweepCell& c, double Nm, int step) {
  TrialSpec s;
  s.seed = mix(cfg.seed * 1000003ull + static_cast<uint64_t>(c.region) * 7919ull +
               static_cast<uint64_t>(c.from_deg) * 31ull + static_cast<uint64_t>(step)) %
               1000000000ull +
           1;
  s.region = c.region;
  s.magnitude_Nm = Nm;
  s.from_deg = c.from_deg;
  s.duration_s = cfg.sweep_duration_s;
  // The latest push time of the campaign (1.5 s): the estimator flags the first second of a run
  // as fallen (its start-up tilt), so at 1.0 s the active controllers were still leaving their
  // safe stance when the push came, and passive was not. At 1.5 s all of them stand.
  s.t_push_s = cfg.push_t_max_s;
  s.length_s = cfg.push_t_max_s + cfg.sweep_after_s;
  s.controller = c.controller;
  s.record = cfg.all_series;
  return s;
}

// p50 and p95 (nearest rank) of the values, {} when there are none.
nlohmann::json percentiles(std::vector<double> v) {
  if (v.empty()) return nlohmann::json::object();
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const auto i = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
    return v[std::min(i, v.size() - 1)];
  };
  return {{"p50", at(0.5)}, {"p95", at(0.95)}, {"n", v.size()}};
}

}  // namespace

double push_impulse_Nms(double peak_Nm, double duration_s) {
  return 2.0 * peak_Nm * duration_s / kPi;
}

std::vector<SweepCell> run_impulse_sweep(const TrialContext& ctx) {
  const CampaignConfig& cfg = ctx.campaign;
  std::vector<SweepCell> cells;
  for (const std::string& ctl : cfg.controllers)
    for (int r : cfg.regions) {
      const bool cor = coronal_region(r);
      for (double from : cor ? std::vector<double>{90, 270} : std::vector<double>{0, 180}) {
        SweepCell c;
        c.controller = ctl;
        c.region = r;
        c.from_deg = from;
        c.direction = from == 0 ? "front" : from == 180 ? "back" : from == 90 ? "left" : "right";
        c.lo_Nm = 0;
        c.hi_Nm = cfg.sweep_max_Nm;
        cells.push_back(c);
      }
    }
  // Step 0 tries the cap; then each step halves every cell's bracket. All cells' trials of one
  // step run in parallel.
  for (int step = 0; step <= cfg.sweep_iterations; ++step) {
    std::vector<TrialSpec> specs;
    std::vector<double> tried;
    for (const SweepCell& c : cells) {
      const double Nm = step == 0 ? c.hi_Nm : 0.5 * (c.lo_Nm + c.hi_Nm);
      specs.push_back(sweep_spec(cfg, c, Nm, step));
      tried.push_back(Nm);
    }
    std::vector<TrialResult> res = run_trials(ctx, specs, cfg.threads, cfg.progress);
    for (size_t i = 0; i < cells.size(); ++i) {
      SweepCell& c = cells[i];
      const bool survived = !res[i].fallen && !res[i].sim_fault;
      if (step == 0) {
        c.fell_at_cap = !survived;
        if (survived) c.lo_Nm = c.hi_Nm;
      } else if (c.fell_at_cap) {
        (survived ? c.lo_Nm : c.hi_Nm) = tried[i];
      }
      if (step == 0 || c.fell_at_cap) c.trials.push_back(std::move(res[i]));
    }
  }
  return cells;
}

nlohmann::json sweep_summary(const CampaignConfig& cfg, const std::vector<SweepCell>& cells) {
  nlohmann::json rows = nlohmann::json::array();
  // best[region/direction][controller] = largest survived N·m
  std::map<std::string, std::map<std::string, double>> best;
  for (const SweepCell& c : cells) {
    int survived = 0, returned = 0, swings = 0, stepped = 0, stepped_survived = 0;
    std::vector<double> decision_ms, touchdown_ms;
    for (const TrialResult& t : c.trials) {
      if (t.steps > 0) {
        ++stepped;
        decision_ms.push_back(t.step_decision_ms);
        if (t.step_touchdown_ms >= 0) touchdown_ms.push_back(t.step_touchdown_ms);
      }
      if (t.fallen || t.sim_fault) continue;
      ++survived;
      stepped_survived += t.steps > 0 ? 1 : 0;
      returned += t.returned_to_standing ? 1 : 0;
      swings += t.second_swing ? 1 : 0;
    }
    const std::string key = "R" + std::to_string(c.region) + "/" + c.direction;
    best[key][c.controller] = c.lo_Nm;
    rows.push_back(
        {{"controller", c.controller},
         {"region", "R" + std::to_string(c.region)},
         {"direction", c.direction},
         {"largest_survived_Nm", c.lo_Nm},
         {"largest_survived_impulse_Nms", push_impulse_Nms(c.lo_Nm, cfg.sweep_duration_s)},
         {"first_fall_Nm", c.fell_at_cap ? c.hi_Nm : -1.0},
         {"capped", !c.fell_at_cap},
         {"trials", static_cast<int>(c.trials.size())},
         {"survived", survived},
         {"returned_to_standing", returned},
         {"second_swings", swings},
         {"returned_share", survived > 0 ? static_cast<double>(returned) / survived : 0.0},
         {"stepped", stepped},
         {"stepped_and_survived", stepped_survived},
         {"step_decision_ms", percentiles(decision_ms)},
         {"step_touchdown_ms", percentiles(touchdown_ms)}});
  }
  nlohmann::json ratios = nlohmann::json::object();
  for (const auto& [key, per] : best) {
    nlohmann::json r = nlohmann::json::object();
    // The value of current sensing: a controller on the current-based estimate against the same
    // controller on the IMU-only one (an "@imu" entry), the same pushes.
    for (const auto& [name, Nm] : per) {
      const ControllerEntry e = parse_controller_entry(name);
      if (e.imu_estimate && Nm > 0 && per.count(e.controller))
        r[e.controller + "_current_over_imu"] = per.at(e.controller) / Nm;
    }
    if (!per.count("poise")) {
      if (!r.empty()) ratios[key] = r;
      continue;
    }
    const double p = per.at("poise");
    if (per.count("passive") && per.at("passive") > 0)
      r["poise_over_passive"] = p / per.at("passive");
    double other = 0;
    for (const char* n : {"ankle", "hip", "thesis"})
      if (per.count(n)) other = std::max(other, per.at(n));
    if (other > 0) r["poise_over_best_of_ankle_hip_thesis"] = p / other;
    if (per.count("imu_step") && per.at("imu_step") > 0)
      r["poise_over_imu_step"] = p / per.at("imu_step");
    ratios[key] = r;
  }
  return {{"duration_s", cfg.sweep_duration_s},
          {"iterations", cfg.sweep_iterations},
          {"cap_Nm", cfg.sweep_max_Nm},
          {"cells", rows},
          {"ratios", ratios}};
}

std::string sweep_summary_text(const nlohmann::json& s) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-10s %-4s %-6s %10s %10s %8s %9s %7s\n", "ctl", "reg",
                "dir", "max_Nm", "max_Nms", "survived", "returned", "stepped");
  o << "impulse sweep (half-sine, " << s["duration_s"].get<double>() << " s):\n" << line;
  for (const auto& r : s["cells"]) {
    std::snprintf(line, sizeof line, "%-10s %-4s %-6s %9.2f%s %10.3f %8d %8.0f%% %7d\n",
                  r["controller"].get<std::string>().c_str(),
                  r["region"].get<std::string>().c_str(), r["direction"].get<std::string>().c_str(),
                  r["largest_survived_Nm"].get<double>(), r["capped"].get<bool>() ? "+" : " ",
                  r["largest_survived_impulse_Nms"].get<double>(), r["survived"].get<int>(),
                  100.0 * r["returned_share"].get<double>(), r["stepped"].get<int>());
    o << line;
  }
  for (const auto& [key, r] : s["ratios"].items()) {
    o << key << ":";
    for (const auto& [k, v] : r.items()) {
      std::snprintf(line, sizeof line, " %s %.2f", k.c_str(), v.get<double>());
      o << line;
    }
    o << "\n";
  }
  return o.str();
}

void write_sweep_svgs(const std::string& dir, const std::vector<SweepCell>& cells,
                      double duration_s) {
  std::map<std::string, std::vector<const SweepCell*>> groups;
  for (const SweepCell& c : cells)
    groups["R" + std::to_string(c.region) + "_" + c.direction].push_back(&c);
  for (const auto& [name, list] : groups) {
    svg::Figure fig;
    fig.title = "Survival against impulse, " + name;
    fig.x_label = "angular impulse about the feet (N·m·s)";
    double x_max = 0;
    for (const SweepCell* c : list)
      for (const TrialResult& t : c->trials)
        x_max = std::max(x_max, push_impulse_Nms(t.spec.magnitude_Nm, duration_s));
    fig.t1 = std::max(x_max, 1e-6) * 1.05;
    // One panel per controller: every trial at its impulse, on the row of its outcome, and
    // the largest survived impulse as a step from "survived" down to "fell".
    for (const SweepCell* c : list) {
      svg::Panel p;
      p.title = c->controller;
      p.y_names = {"fell", "survived", "back to standing"};
      const double lo = push_impulse_Nms(c->lo_Nm, duration_s);
      char label[64];
      std::snprintf(label, sizeof label, "survived up to %.3f N·m·s", lo);
      svg::Series bound{label, {}, {}, true};
      bound.t = {0.0, lo, lo, fig.t1};
      bound.v = {1.0, 1.0, 0.0, 0.0};
      svg::Series trials{"trials", {}, {}};
      trials.points = true;
      for (const TrialResult& t : c->trials) {
        trials.t.push_back(push_impulse_Nms(t.spec.magnitude_Nm, duration_s));
        const bool survived = !t.fallen && !t.sim_fault;
        trials.v.push_back(!survived ? 0.0 : (t.returned_to_standing ? 2.0 : 1.0));
      }
      p.series = {std::move(bound), std::move(trials)};
      fig.panels.push_back(std::move(p));
    }
    svg::write(dir + "/sweep_" + name + ".svg", fig, "--plots");
  }
}

}  // namespace poise::campaign
