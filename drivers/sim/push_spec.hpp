#pragma once
// A push on the simulated robot, as the command line writes it (poised and poise-emu: --push SPEC):
//
//   REGION:MAGNITUDE@TIME[,from=DIR][,dur=SECONDS][,shape=halfsine|rect][,off=DX/DY/DZ]
//
//   REGION     R1 .. R10 (docs/method.md §7; R8 is this project's pelvis push, docs/sim.md)
//   MAGNITUDE  soft | medium (presets in the sim YAML), or <x>Nm (peak torque about the feet:
//              horizontal force times the height of the point above the floor), or <x>N (peak
//              force)
//   TIME       seconds from the start of the run, optionally with an "s"
//   DIR        where the push comes from: front | back | left | right, or an angle in degrees
//              (0 front, 90 left, 180 back, 270 right, seen from above); default per region
//   dur        length of the push; default from the preset / sim YAML
//   shape      halfsine (default) or rect
//   off        where within the region's area: an offset from the region's point, in the
//              link's frame, metres (campaigns draw it at random within each region's area)
//
// Examples: R1:medium@1.0   R9:2.5Nm@0.5   R9:12N@2,from=right,dur=0.05,shape=rect

#include <array>
#include <string>

namespace poise::sim {

enum class PushMagnitude { kPreset, kTorqueNm, kForceN };
enum class PushShape { kHalfSine, kRect };

inline constexpr int kPushRegions = 10;

struct PushSpec {
  std::string text;  // as written, for messages and the push log
  int region = 0;    // 1..10
  double t_s = 0.0;  // start, from the run's start. Unit: [s]
  PushMagnitude kind = PushMagnitude::kPreset;
  std::string preset;  // kPreset: "soft" or "medium"
  double value = 0.0;  // kTorqueNm: [N·m]; kForceN: [N]
  bool has_from = false;
  double from_deg = 0.0;    // where the push comes from. Unit: [deg]
  double duration_s = 0.0;  // <= 0: default
  bool has_shape = false;
  PushShape shape = PushShape::kHalfSine;
  std::array<double, 3> offset_B{};  // from the region's point, link frame. Unit: [m]
};

// Parses one spec. Throws ConfigError("command line", "--push", reason) on a malformed spec,
// an unknown region or preset, a negative time or a non-positive magnitude or duration.
PushSpec parse_push_spec(const std::string& text);

// Throws ConfigError when the push starts at or after the end of a run of duration_s.
void check_push_in_run(const PushSpec& spec, double duration_s);

const char* push_region_name(int region);  // "R1" .. "R10"
const char* push_shape_name(PushShape shape);

}  // namespace poise::sim
