#pragma once
// The labels file of pushes given to the robot while `poised --record` ran
// (docs/robot-setup.md §4): its one reader (poise-train) and its one writer (poise-monitor,
// which stamps the lines a person types as they push). Not RT.
//
//   pushes:
//     - {recording: pushes_1.rec, t_s: 12.4, region: R1, from: front, magnitude_Nm: 1.8}
//     - {recording: pushes_1.rec, loop_time_s: 8123.4567, region: R9, from: left}
//
// A push's time is either t_s, seconds after the recording's first cycle (what a person reads
// off a plot), or loop_time_s, the loop's own time as the recording's cycles and telemetry's
// samples carry it (CLOCK_MONOTONIC on the robot), which is what the monitor knows live.
// `from`: front | back | left | right or degrees (0 front, 90 left, 180 back, 270 right);
// magnitude_Nm (peak torque about the feet, where a force gauge measured it) is optional.

#include <optional>
#include <string>
#include <vector>

namespace poise::labels {

struct PushLabel {
  std::string recording;              // the recording's file name (no folder)
  double t_s = 0;                     // after the recording's first cycle (when no loop time)
  std::optional<double> loop_time_s;  // the loop's own time, when stamped so
  int region = 0;                     // 1..10 (docs/method.md §7)
  double from_deg = 0;                // where it came from
  double magnitude_Nm = 0;            // 0: not measured
  std::string file;                   // the labels file, for messages
  std::string field;                  // "pushes[3]", for messages
};

// Every error is a ConfigError(file, field, reason).
std::vector<PushLabel> load_push_labels(const std::string& path);

// Writes every label, in order, to path: to a temporary file beside it, then renamed over it,
// so that a monitor stopped mid-write never leaves half a file. ConfigError(path, "", reason)
// when it cannot.
void write_push_labels(const std::string& path, const std::vector<PushLabel>& labels);

// The labels of one recording (by its file name), in file order, each with t_s after the
// recording's first cycle: a loop-time label is taken relative to first_loop_time_s. A
// loop-time label outside [first, last] is a ConfigError naming it: it was stamped while
// another recording ran.
std::vector<PushLabel> labels_of_recording(const std::vector<PushLabel>& all,
                                           const std::string& recording,
                                           double first_loop_time_s, double last_loop_time_s);

// "R1", "r10" -> 1, 10; nullopt for anything else.
std::optional<int> parse_region(const std::string& s);
// front/back/left/right or degrees in [-360, 720]; nullopt for anything else.
std::optional<double> parse_from(const std::string& s);

// A line typed live: "REGION FROM [MAGNITUDE_NM]", e.g. "R1 front 5", "R9 left", "R3 45 2.5".
// Sets region, from_deg and magnitude_Nm; nullopt, with the reason in error, when the line is
// not one.
std::optional<PushLabel> parse_typed_label(const std::string& line, std::string& error);

// "R1 from front, 5 N m" (or "..., no magnitude"), for the monitor's confirmation.
std::string describe(const PushLabel& l);

}  // namespace poise::labels
