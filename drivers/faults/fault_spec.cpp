#include "drivers/faults/fault_spec.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "rt/config_error.hpp"

namespace poise::faults {
namespace {

[[noreturn]] void fail(const std::string& flag, const std::string& text, const std::string& why) {
  throw ConfigError("command line", flag, "'" + text + "': " + why);
}

// A whole-string decimal number, optionally ending in "s"; false if it is not one.
bool parse_seconds(std::string_view s, double& out) {
  if (s.size() > 1 && s.back() == 's') s.remove_suffix(1);
  if (s.empty()) return false;
  const std::string buf(s);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(buf.c_str(), &end);
  if (errno != 0 || end != buf.c_str() + buf.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

struct KindName {
  FaultKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {{FaultKind::kStale, "stale"}, {FaultKind::kNan, "nan"},
                               {FaultKind::kStuck, "stuck"}, {FaultKind::kNoise, "noise"},
                               {FaultKind::kDead, "dead"},   {FaultKind::kLimp, "limp"},
                               {FaultKind::kOverrun, "overrun"}};

// The kinds each device can have, as a bit per FaultKind.
unsigned allowed_kinds(FaultTarget t) {
  const auto bit = [](FaultKind k) { return 1u << static_cast<unsigned>(k); };
  switch (t) {
    case FaultTarget::kCurrentBoard:
    case FaultTarget::kImu:
      return bit(FaultKind::kStale) | bit(FaultKind::kNan) | bit(FaultKind::kStuck) |
             bit(FaultKind::kNoise) | bit(FaultKind::kDead);
    case FaultTarget::kServos:
      return bit(FaultKind::kStale) | bit(FaultKind::kNan) | bit(FaultKind::kDead) |
             bit(FaultKind::kLimp);
    case FaultTarget::kServo:
      return bit(FaultKind::kNan) | bit(FaultKind::kLimp);
    case FaultTarget::kLoop:
      return bit(FaultKind::kOverrun);
  }
  return 0;
}

std::string allowed_list(FaultTarget t) {
  std::string s;
  for (const KindName& k : kKinds)
    if (allowed_kinds(t) & (1u << static_cast<unsigned>(k.kind))) s += (s.empty() ? "" : ", ") +
                                                                        std::string(k.name);
  return s;
}

}  // namespace

const char* fault_target_name(FaultTarget t) {
  switch (t) {
    case FaultTarget::kCurrentBoard: return "current_board";
    case FaultTarget::kImu: return "imu";
    case FaultTarget::kServos: return "servos";
    case FaultTarget::kServo: return "servo";
    case FaultTarget::kLoop: return "loop";
  }
  return "?";
}

const char* fault_kind_name(FaultKind k) {
  for (const KindName& n : kKinds)
    if (n.kind == k) return n.name;
  return "?";
}

bool is_sensor_fault(const FaultSpec& spec) {
  return spec.kind != FaultKind::kLimp && spec.kind != FaultKind::kOverrun &&
         !(spec.target == FaultTarget::kServos && spec.kind == FaultKind::kDead);
}

FaultSpec parse_fault_spec(const std::string& text, const std::vector<std::string>& joint_names,
                           const std::string& flag) {
  FaultSpec f;
  f.text = text;
  const std::string_view all(text);
  const auto at = all.find('@');
  if (at == std::string_view::npos) fail(flag, text, "expected WHAT:KIND@T[+DUR]");
  const std::string_view head = all.substr(0, at);
  const auto colon = head.rfind(':');
  if (colon == std::string_view::npos) fail(flag, text, "expected WHAT:KIND before '@'");
  const std::string_view what = head.substr(0, colon);
  const std::string_view kind = head.substr(colon + 1);
  f.device = std::string(what);

  if (what == "current_board") {
    f.target = FaultTarget::kCurrentBoard;
  } else if (what == "imu") {
    f.target = FaultTarget::kImu;
  } else if (what == "servos") {
    f.target = FaultTarget::kServos;
  } else if (what == "loop") {
    f.target = FaultTarget::kLoop;
  } else if (what.substr(0, 6) == "servo:") {
    f.target = FaultTarget::kServo;
    const std::string_view name = what.substr(6);
    for (std::size_t j = 0; j < joint_names.size(); ++j)
      if (name == joint_names[j]) f.joint = static_cast<int>(j);
    if (f.joint < 0) {
      std::string known;
      for (const std::string& n : joint_names) known += (known.empty() ? "" : " ") + n;
      fail(flag, text, "unknown joint '" + std::string(name) + "' (known: " + known + ")");
    }
  } else {
    fail(flag, text, "unknown device '" + std::string(what) +
                         "' (known: current_board, imu, servos, servo:<joint>, loop)");
  }
  bool known_kind = false;
  for (const KindName& k : kKinds)
    if (kind == k.name) {
      f.kind = k.kind;
      known_kind = true;
    }
  if (!known_kind) {
    fail(flag, text, "unknown kind '" + std::string(kind) +
                         "' (known: stale, nan, stuck, noise, dead, limp, overrun)");
  }
  if ((allowed_kinds(f.target) & (1u << static_cast<unsigned>(f.kind))) == 0) {
    fail(flag, text, std::string(fault_target_name(f.target)) + " cannot be '" +
                         std::string(kind) + "' (it can be: " + allowed_list(f.target) + ")");
  }

  std::string_view tail = all.substr(at + 1);
  const auto comma = tail.find(',');
  std::string_view when = tail.substr(0, comma);
  std::string_view opts = comma == std::string_view::npos ? std::string_view{} : tail.substr(comma + 1);
  const auto plus = when.find('+');
  if (!parse_seconds(when.substr(0, plus), f.t_s)) {
    fail(flag, text, "time '" + std::string(when.substr(0, plus)) + "' is not a number of seconds");
  }
  if (f.t_s < 0.0) fail(flag, text, "time must not be negative");
  if (plus != std::string_view::npos) {
    if (!parse_seconds(when.substr(plus + 1), f.dur_s)) {
      fail(flag, text,
           "duration '" + std::string(when.substr(plus + 1)) + "' is not a number of seconds");
    }
    if (!(f.dur_s > 0.0)) fail(flag, text, "duration must be positive");
  }
  while (!opts.empty()) {
    const auto next = opts.find(',');
    const std::string_view opt = opts.substr(0, next);
    opts = next == std::string_view::npos ? std::string_view{} : opts.substr(next + 1);
    const bool is_sigma_A = opt.substr(0, 8) == "sigma_A=";
    if (is_sigma_A || opt.substr(0, 6) == "sigma=") {
      const std::string name = is_sigma_A ? "sigma_A" : "sigma";
      if (f.kind != FaultKind::kNoise) fail(flag, text, name + "= is for noise only");
      const bool board = f.target == FaultTarget::kCurrentBoard;
      if (board && !is_sigma_A) {
        fail(flag, text,
             "the current board's noise is in amps: sigma_A=X (sigma= was the board's ADC "
             "counts, a different current on every board)");
      }
      if (!board && is_sigma_A) {
        fail(flag, text, "sigma_A= is the current board's; the IMU's noise is sigma=X (rad/s, m/s^2)");
      }
      double v = 0;
      const std::string_view value = opt.substr(name.size() + 1);
      if (!parse_seconds(value, v) || opt.back() == 's' || !(v > 0.0)) {
        fail(flag, text, name + " '" + std::string(value) + "' is not a positive number");
      }
      (board ? f.sigma_A : f.sigma_imu) = v;
    } else {
      fail(flag, text, "unknown option '" + std::string(opt) + "' (known: sigma_A=, sigma=)");
    }
  }
  if (f.kind == FaultKind::kNoise && f.target == FaultTarget::kCurrentBoard && !(f.sigma_A > 0.0))
    fail(flag, text, "noise needs sigma_A=X (amps)");
  if (f.kind == FaultKind::kNoise && f.target == FaultTarget::kImu && !(f.sigma_imu > 0.0))
    fail(flag, text, "noise needs sigma=X (rad/s, m/s^2)");
  if (f.kind == FaultKind::kOverrun && !(f.dur_s > 0.0)) {
    fail(flag, text, "overrun needs +DUR (how long the loop stalls)");
  }
  return f;
}

void check_fault_in_run(const FaultSpec& spec, double duration_s, const std::string& flag) {
  if (spec.t_s >= duration_s) {
    fail(flag, spec.text, "starts at " + std::to_string(spec.t_s) + " s, at or after the run's end (" +
                              std::to_string(duration_s) + " s)");
  }
}

}  // namespace poise::faults
