#include "drivers/sim/push_spec.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "rt/config_error.hpp"

namespace poise::sim {
namespace {

[[noreturn]] void fail(const std::string& text, const std::string& why) {
  throw ConfigError("command line", "--push", "'" + text + "': " + why);
}

// A whole-string decimal number with an optional unit suffix; false if it is not one.
bool parse_number(std::string_view s, std::string_view suffix, double& out) {
  if (!suffix.empty() && s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix) {
    s.remove_suffix(suffix.size());
  }
  if (s.empty()) return false;
  const std::string buf(s);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(buf.c_str(), &end);
  if (errno != 0 || end != buf.c_str() + buf.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

const char* push_region_name(int region) {
  static const char* const kNames[] = {"R1", "R2", "R3", "R4", "R5", "R6", "R7", "R8", "R9", "R10"};
  return region >= 1 && region <= kPushRegions ? kNames[region - 1] : "R?";
}

const char* push_shape_name(PushShape shape) {
  return shape == PushShape::kRect ? "rect" : "halfsine";
}

PushSpec parse_push_spec(const std::string& text) {
  PushSpec p;
  p.text = text;
  const std::string_view all(text);
  const auto colon = all.find(':');
  if (colon == std::string_view::npos) fail(text, "expected REGION:MAGNITUDE@TIME");
  const std::string_view region = all.substr(0, colon);
  for (int r = 1; r <= kPushRegions; ++r) {
    if (region == push_region_name(r)) p.region = r;
  }
  if (p.region == 0) {
    fail(text, "unknown region '" + std::string(region) + "' (known: R1 .. R10)");
  }
  const std::string_view rest = all.substr(colon + 1);
  const auto at = rest.find('@');
  if (at == std::string_view::npos) fail(text, "expected '@TIME' after the magnitude");
  const std::string_view mag = rest.substr(0, at);
  if (mag == "soft" || mag == "medium") {
    p.kind = PushMagnitude::kPreset;
    p.preset = std::string(mag);
  } else if (ends_with(mag, "Nm") && parse_number(mag, "Nm", p.value)) {
    p.kind = PushMagnitude::kTorqueNm;
  } else if (ends_with(mag, "N") && parse_number(mag, "N", p.value)) {
    p.kind = PushMagnitude::kForceN;
  } else {
    fail(text, "magnitude '" + std::string(mag) + "' is not soft, medium, <x>Nm or <x>N");
  }
  if (p.kind != PushMagnitude::kPreset && !(p.value > 0.0)) {
    fail(text, "magnitude must be positive");
  }

  std::string_view tail = rest.substr(at + 1);
  const auto comma = tail.find(',');
  const std::string_view time = tail.substr(0, comma);
  if (!parse_number(time, "s", p.t_s))
    fail(text, "time '" + std::string(time) + "' is not a number");
  if (p.t_s < 0.0) fail(text, "time must not be negative");

  tail = comma == std::string_view::npos ? std::string_view{} : tail.substr(comma + 1);
  while (!tail.empty()) {
    const auto next = tail.find(',');
    const std::string_view opt = tail.substr(0, next);
    tail = next == std::string_view::npos ? std::string_view{} : tail.substr(next + 1);
    const auto eq = opt.find('=');
    if (eq == std::string_view::npos)
      fail(text, "option '" + std::string(opt) + "' is not key=value");
    const std::string_view key = opt.substr(0, eq);
    const std::string_view val = opt.substr(eq + 1);
    if (key == "from") {
      p.has_from = true;
      if (val == "front") {
        p.from_deg = 0.0;
      } else if (val == "left") {
        p.from_deg = 90.0;
      } else if (val == "back") {
        p.from_deg = 180.0;
      } else if (val == "right") {
        p.from_deg = 270.0;
      } else if (!parse_number(val, "deg", p.from_deg)) {
        fail(text, "direction '" + std::string(val) +
                       "' is not front, back, left, right or an angle in degrees");
      }
    } else if (key == "dur") {
      if (!parse_number(val, "s", p.duration_s) || !(p.duration_s > 0.0)) {
        fail(text, "duration '" + std::string(val) + "' is not a positive number of seconds");
      }
    } else if (key == "shape") {
      p.has_shape = true;
      if (val == "halfsine") {
        p.shape = PushShape::kHalfSine;
      } else if (val == "rect") {
        p.shape = PushShape::kRect;
      } else {
        fail(text, "shape '" + std::string(val) + "' is not halfsine or rect");
      }
    } else if (key == "off") {
      // DX/DY/DZ in metres; a push point must stay on the link, so keep it small.
      std::string_view v = val;
      for (int k = 0; k < 3; ++k) {
        const auto slash = v.find('/');
        if ((k < 2) == (slash == std::string_view::npos) ||
            !parse_number(v.substr(0, slash), "", p.offset_B[static_cast<std::size_t>(k)]) ||
            std::abs(p.offset_B[static_cast<std::size_t>(k)]) > 0.5)
          fail(text,
               "offset '" + std::string(val) + "' is not DX/DY/DZ in metres (each within 0.5)");
        v = slash == std::string_view::npos ? std::string_view{} : v.substr(slash + 1);
      }
    } else {
      fail(text, "unknown option '" + std::string(key) + "' (known: from, dur, shape, off)");
    }
  }
  return p;
}

void check_push_in_run(const PushSpec& spec, double duration_s) {
  if (spec.t_s >= duration_s) {
    fail(spec.text, "starts at " + std::to_string(spec.t_s) + " s, at or after the run's end (" +
                        std::to_string(duration_s) + " s)");
  }
}

}  // namespace poise::sim
