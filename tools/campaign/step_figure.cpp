#include "tools/campaign/step_figure.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "policy/balance/policy_names.hpp"
#include "tools/ga/offscreen_renderer.hpp"
#include "tools/ga/png_file.hpp"
#include "tools/svg/svg_figure.hpp"

namespace poise::campaign {

namespace {

constexpr int kViewW = 320, kViewH = 400;
constexpr double kFromBefore_s = 0.1, kToAfter_s = 1.2;

std::string direction_name(double from_deg) {
  return from_deg == 0 ? "front" : from_deg == 180 ? "back" : from_deg == 90 ? "left" : "right";
}

}  // namespace

TrialResult write_step_figure(const TrialContext& ctx) {
  const CampaignConfig& cfg = ctx.campaign;
  TrialSpec spec;
  spec.seed = cfg.seed;
  spec.region = cfg.step_region;
  spec.magnitude_Nm = cfg.step_Nm;
  spec.from_deg = cfg.step_from_deg;
  spec.duration_s = cfg.sweep_duration_s;
  spec.t_push_s = cfg.push_t_max_s;
  spec.length_s = cfg.push_t_max_s + cfg.sweep_after_s;
  spec.controller = cfg.controllers.front();
  spec.record = true;
  char name[96];
  std::snprintf(name, sizeof name, "step_R%d_%s_%gNm", spec.region,
                direction_name(spec.from_deg).c_str(), spec.magnitude_Nm);
  const std::filesystem::path dir(cfg.step_figure_dir);
  std::filesystem::create_directories(dir);

  // Frames: the renderer is made on the first frame (it needs the simulator's model).
  std::unique_ptr<ga::OffscreenRenderer> renderer;
  double next_frame_s = spec.t_push_s - kFromBefore_s;
  int frame = 0;
  const bool coronal = spec.region == 9 || spec.region == 10;
  double look_x = 0, look_y = 0, height_m = 0;
  const TrialHook hook = [&](double t_s, const sim::SimRobot& robot) {
    if (t_s + 1e-9 < next_frame_s || t_s > spec.t_push_s + kToAfter_s) return;
    next_frame_s += cfg.step_frame_s;
    const mjModel* m = robot.model();
    const mjData* d = robot.data();
    const int root = m->body_rootid[1];
    if (!renderer) {
      renderer = std::make_unique<ga::OffscreenRenderer>(m, kViewW, kViewH);
      // A fixed camera on where the robot stood, so the step is seen against the floor.
      look_x = d->xpos[3 * root + 0], look_y = d->xpos[3 * root + 1];
      height_m = std::max(0.2, 2.0 * d->xpos[3 * root + 2]);  // as the pose pictures frame it
    }
    ga::CameraView view;
    view.lookat_m[0] = look_x, view.lookat_m[1] = look_y, view.lookat_m[2] = 0.5 * height_m;
    view.distance_m = 2.0 * height_m;
    view.elevation_deg = -12.0;
    view.azimuth_deg = coronal ? 0.0 : -90.0;  // from behind (looking along +x) or its left
    char label[64];
    std::snprintf(label, sizeof label, "t = %+.2f s", t_s - spec.t_push_s);
    char file[160];
    std::snprintf(file, sizeof file, "%s_%02d.png", name, frame++);
    ga::write_png((dir / file).string(), renderer->render(d, view, label));
  };
  TrialResult r = run_trial(ctx, spec, hook);

  svg::Figure f;
  f.t0 = spec.t_push_s - kFromBefore_s;
  f.t1 = std::min(spec.t_push_s + kToAfter_s, spec.length_s);
  char title[256];
  std::snprintf(title, sizeof title,
                "%s, R%d %.1f N·m from the %s (half-sine %.2f s at %.2f s, seed %llu): %s, %d "
                "step(s)",
                spec.controller.c_str(), spec.region, spec.magnitude_Nm,
                direction_name(spec.from_deg).c_str(), spec.duration_s, spec.t_push_s,
                static_cast<unsigned long long>(spec.seed), r.fallen ? "fell" : "stood", r.steps);
  f.title = title;
  f.markers.push_back({spec.t_push_s, "push"});
  if (r.step_decision_ms >= 0)
    f.markers.push_back({spec.t_push_s + 1e-3 * r.step_decision_ms, "decision"});
  if (r.step_touchdown_ms >= 0)
    f.markers.push_back({spec.t_push_s + 1e-3 * r.step_touchdown_ms, "touchdown"});
  auto series = [&](const std::string& label, auto value, bool step = false) {
    svg::Series s;
    s.name = label;
    s.step = step;
    for (const SeriesPoint& p : r.series) {
      if (p.t_s < f.t0 || p.t_s > f.t1) continue;
      s.t.push_back(p.t_s);
      s.v.push_back(value(p));
    }
    return s;
  };
  const auto axis_panel = [&](const char* title_text, int ax) {
    return svg::Panel{
        title_text,
        "m",
        {series("capture point (controller)",
                [ax](const SeriesPoint& p) { return ax == 0 ? p.cp_x : p.cp_y; }),
         series("capture point (true)",
                [ax](const SeriesPoint& p) { return ax == 0 ? p.true_cp_x : p.true_cp_y; }),
         series("centre of mass", [ax](const SeriesPoint& p) { return ax == 0 ? p.com_x : p.com_y; }),
         series("left sole", [ax](const SeriesPoint& p) { return ax == 0 ? p.foot_x[0] : p.foot_y[0]; }),
         series("right sole",
                [ax](const SeriesPoint& p) { return ax == 0 ? p.foot_x[1] : p.foot_y[1]; })},
        {},
        true};
  };
  svg::Panel z{"Sole centres' height above the floor",
               "m",
               {series("left sole", [](const SeriesPoint& p) { return p.foot_z[0]; }),
                series("right sole", [](const SeriesPoint& p) { return p.foot_z[1]; })},
               {},
               true};
  svg::Panel st{"Policy state", "", {series("state", [](const SeriesPoint& p) {
                                         return static_cast<double>(p.state);
                                       }, true)},
                {}, true};
  for (int k = 0; k < kBalanceStateCount; ++k)
    st.y_names.push_back(to_string(static_cast<BalanceState>(k)));
  f.panels = {axis_panel("Forward (x, from midway between the standing soles)", 0),
              axis_panel("Sideways (y, left positive)", 1), z, st};
  svg::write((dir / (std::string(name) + ".svg")).string(), f, "--step-figure");
  return r;
}

}  // namespace poise::campaign
