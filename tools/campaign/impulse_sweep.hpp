#pragma once
// poise-campaign --sweep impulse: per controller, region and direction, the largest
// push the robot survives, found by a seeded bisection over the push's peak torque about the
// feet (the impulse is reported too: a half-sine of peak T and length d carries 2·T·d/π N·m·s),
// and the share of survived trials that came back to standing without a fall or a second swing.
// Every controller meets the same seeds at the same bisection step. Not RT.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tools/campaign/trial.hpp"

namespace poise::campaign {

struct SweepCell {
  std::string controller;
  int region = 1;
  double from_deg = 0;          // where the pushes come from
  std::string direction;        // front, back, left, right
  double lo_Nm = 0, hi_Nm = 0;  // survived lo, fell at hi (hi = the cap if never fell)
  bool fell_at_cap = false;     // the cap was tested and the robot fell there
  std::vector<TrialResult> trials;
};

// Angular impulse of a half-sine push. Unit: [N·m·s]
double push_impulse_Nms(double peak_Nm, double duration_s);

// Runs the sweep for cfg.controllers × cfg.regions × the region's two directions.
std::vector<SweepCell> run_impulse_sweep(const TrialContext& ctx);

// Summary rows (largest survived, return share) and the ratios the issue asks for.
nlohmann::json sweep_summary(const CampaignConfig& cfg, const std::vector<SweepCell>& cells);
std::string sweep_summary_text(const nlohmann::json& summary);

// One SVG per region and direction (tools/svg): a panel per controller with each trial at its
// impulse on the row of its outcome (fell, survived, back to standing) and its survival step.
void write_sweep_svgs(const std::string& dir, const std::vector<SweepCell>& cells,
                      double duration_s);

}  // namespace poise::campaign
