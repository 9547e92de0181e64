// poise-plot: one poised recording drawn as the thesis drew its trials (Figs 13.2–13.9):
// each current channel, the sagittal and coronal sums, the tilt, and the policy's state, all
// against time with the run's events marked; the whole run, and each push close up.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_names.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/pipeline/recording_format.hpp"
#include "rt/poised/telemetry_fill.hpp"
#include "tools/export/recording_robot.hpp"
#include "tools/svg/svg_figure.hpp"

namespace {

constexpr const char* kHelp =
    R"(usage: poise-plot RUN.rec --out DIR [--robot ROBOT.yaml] [--before S]
                  [--after S]
Draws a poised recording (poised --record) as SVG figures in DIR, against time (s):
  run.svg        the whole run
  push_N.svg     each detected push, from --before s before its onset to --after s after
                 (default 0.2 and 1.2, the thesis's window)
Each figure has four panels: every current channel's counts over the standing baseline, the
sagittal and coronal sums (the thesis's Current_sum), the estimator's tilt (pitch, roll, in
degrees), and the policy's state; dashed lines mark events (push onset, classification,
policy transitions with their reasons, safe mode).
  --robot FILE   robot description YAML for the channel names (default: the one named by the
                 poised configuration the recording was made with)
Prints one JSON line naming the files written. Exit 0; 2 on a bad argument or a file that is
not a recording (message names file and reason).
)";

struct Event {
  double t_s;
  std::string label;
  bool onset;
};

std::string label(const poise::TelemetryEvent& e) {
  namespace tn = poise::telemetry_names;
  switch (e.kind) {
    case poise::TelemetryEventKind::kClassification:
      return std::string(tn::region(e.region)) + " " + tn::magnitude(e.magnitude);
    case poise::TelemetryEventKind::kPolicyTransition:
      return std::string(tn::policy_state(e.to_state)) + " (" + tn::reason(e.reason) + ")";
    case poise::TelemetryEventKind::kSafeModeEntered:
      return "safe";
    case poise::TelemetryEventKind::kSafeModeLeft:
      return "safe off";
    default:
      return e.text;
  }
}

poise::svg::Figure figure(const poise::rt::Recording& rec, const poise::RecordingRobot& robot,
                          const std::vector<Event>& events, double t0, double t1,
                          const std::string& title) {
  using poise::svg::Panel;
  using poise::svg::Series;
  poise::svg::Figure f;
  f.title = title;
  f.t0 = t0;
  f.t1 = t1;
  for (const Event& e : events) f.markers.push_back({e.t_s, e.label});
  const std::size_t nc = rec.header.n_channels;
  Panel currents{"Joint currents per channel (ADC counts, as the board reports them)",
                 "counts",
                 {},
                 {},
                 false};
  currents.series.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    currents.series[c].name =
        c < robot.channel_names.size() ? robot.channel_names[c] : "ch" + std::to_string(c);
  }
  Panel sums{"Summed currents over standing: sagittal and coronal (Current_sum)",
             "counts",
             {{"sagittal", {}, {}, false}, {"coronal", {}, {}, false}},
             {},
             true};
  Panel tilt{"Tilt from the IMU (pitch positive forwards, roll positive left)",
             "deg",
             {{"pitch", {}, {}, false}, {"roll", {}, {}, false}},
             {},
             true};
  Panel state{"Policy state", "", {{"state", {}, {}, true}}, {}, true};
  for (int s = 0; s < poise::kBalanceStateCount; ++s) {
    state.y_names.emplace_back(poise::to_string(static_cast<poise::BalanceState>(s)));
  }
  for (const poise::rt::CycleRecord& r : rec.cycles) {
    const double t = static_cast<double>(r.t_ns) * 1e-9;
    if (t < t0 || t > t1) continue;
    for (std::size_t c = 0; c < nc && c < poise::kMaxCurrentChannels; ++c) {
      currents.series[c].t.push_back(t);
      currents.series[c].v.push_back(r.in.current.counts[c]);
    }
    sums.series[0].t.push_back(t);
    sums.series[0].v.push_back(r.est.sagittal_counts);
    sums.series[1].t.push_back(t);
    sums.series[1].v.push_back(r.est.coronal_counts);
    tilt.series[0].t.push_back(t);
    tilt.series[0].v.push_back(r.est.tilt_pitch_rad * 180.0 / M_PI);
    tilt.series[1].t.push_back(t);
    tilt.series[1].v.push_back(r.est.tilt_roll_rad * 180.0 / M_PI);
    state.series[0].t.push_back(t);
    state.series[0].v.push_back(static_cast<double>(r.pol.state));
  }
  f.panels = {currents, sums, tilt, state};
  return f;
}

int run(int argc, char** argv) {
  // The recording is the one argument that is not a flag or a flag's value.
  const poise::CliArgs args(argc, argv, {.valued = {"--out", "--robot", "--before", "--after"}, .positionals = true});
  if (args.positionals().size() > 1) {
    throw poise::ConfigError("command line", args.positionals()[1], "a second recording");
  }
  const std::string input = args.positionals().empty() ? "" : args.positionals()[0];
  if (args.help()) {
    std::cout << kHelp;
    return poise::kExitOk;
  }
  if (input.empty()) throw poise::ConfigError("command line", "RUN.rec", "no recording given");
  const std::string out = args.required("--out");
  const double before = args.real("--before", 0.2, 0.0, 60.0);
  const double after = args.real("--after", 1.2, 0.01, 60.0);
  const poise::rt::Recording rec = poise::rt::read_recording(input);
  if (rec.cycles.empty()) throw poise::ConfigError(input, "cycles", "the recording has none");
  const poise::RecordingRobot robot =
      poise::recording_robot(input, rec.header, args.str("--robot", ""));
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw poise::ConfigError(out, "--out", "cannot create: " + ec.message());

  // The run's events, as telemetry reports them.
  std::vector<Event> events;
  poise::TelemetryFill fill;
  std::array<poise::TelemetryEvent, poise::TelemetryFill::kMaxEvents> ev{};
  for (const poise::rt::CycleRecord& r : rec.cycles) {
    const int n = fill.events(r, ev);
    for (int k = 0; k < n; ++k) {
      const poise::TelemetryEvent& e = ev[static_cast<std::size_t>(k)];
      const bool onset = e.kind == poise::TelemetryEventKind::kInfo && r.est.push_onset;
      events.push_back({static_cast<double>(e.t_ns) * 1e-9, onset ? "push" : label(e), onset});
    }
  }
  const double t_first = static_cast<double>(rec.cycles.front().t_ns) * 1e-9;
  const double t_last = static_cast<double>(rec.cycles.back().t_ns) * 1e-9;
  nlohmann::json j;
  j["recording"] = input;
  std::vector<std::string> files;
  const std::string base = std::filesystem::path(input).filename().string();
  const std::string run_file = (std::filesystem::path(out) / "run.svg").string();
  poise::svg::write(run_file,
                    figure(rec, robot, events, t_first, t_last,
                           base + ": " + std::to_string(rec.cycles.size()) + " cycles at " +
                               std::to_string(static_cast<int>(rec.header.rate_hz)) + " Hz, " +
                               rec.header.driver + " (dashed: events)"),
                    "--out");
  files.push_back(run_file);
  int k = 0;
  for (const Event& e : events) {
    if (!e.onset) continue;
    ++k;
    const std::string file =
        (std::filesystem::path(out) / ("push_" + std::to_string(k) + ".svg")).string();
    char title[256];
    std::snprintf(title, sizeof title, "%s: push %d, onset at %.3f s (dashed: events)",
                  base.c_str(), k, e.t_s);
    poise::svg::write(file,
                      figure(rec, robot, events, std::max(t_first, e.t_s - before),
                             std::min(t_last, e.t_s + after), title),
                      "--out");
    files.push_back(file);
  }
  j["files"] = files;
  j["events"] = events.size();
  std::cout << j.dump() << "\n";
  return poise::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return poise::run_program("poise-plot", run, argc, argv); }
