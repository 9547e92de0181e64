#include "tools/labels/push_labels.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::labels {

namespace {

struct Side {
  const char* name;
  double deg;
};
constexpr Side kSides[] = {{"front", 0}, {"left", 90}, {"back", 180}, {"right", 270}};

std::optional<double> parse_number(const std::string& s) {
  double v = 0;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  if (s.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Shortest text that reads back as the same double.
std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string from_text(double deg) {
  for (const Side& s : kSides)
    if (deg == s.deg) return s.name;
  return number_text(deg);
}

// A recording's name as a YAML double-quoted scalar, whatever characters it has.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::optional<int> parse_region(const std::string& s) {
  if (s.size() < 2 || s.size() > 3 || (s[0] != 'R' && s[0] != 'r')) return std::nullopt;
  int v = 0;
  const auto r = std::from_chars(s.data() + 1, s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v < 1 || v > 10) return std::nullopt;
  return v;
}

std::optional<double> parse_from(const std::string& s) {
  for (const Side& side : kSides)
    if (s == side.name) return side.deg;
  const auto v = parse_number(s);
  if (!v || *v < -360 || *v > 720) return std::nullopt;
  return v;
}

std::vector<PushLabel> load_push_labels(const std::string& path) {
  const yaml::Fields root = yaml::Fields::load(path);
  root.known({"pushes"});
  const yaml::Fields list = root.list("pushes", 1);
  std::vector<PushLabel> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const yaml::Fields e = list[k];
    e.known({"recording", "t_s", "loop_time_s", "region", "from", "magnitude_Nm"});
    PushLabel l;
    l.file = path;
    l.field = "pushes[" + std::to_string(k) + "]";
    l.recording = e.get<std::string>("recording");
    if (l.recording.empty()) e.fail("recording", "must not be empty");
    if (e.has("t_s") == e.has("loop_time_s")) {
      e.fail("t_s", "give exactly one of t_s (after the recording's first cycle) and loop_time_s");
    }
    if (e.has("t_s")) l.t_s = e.number("t_s", 0, 1e7);
    if (e.has("loop_time_s")) l.loop_time_s = e.number("loop_time_s", 0, 1e10);
    const auto region = e.get<std::string>("region");
    const auto r = parse_region(region);
    if (!r) e.fail("region", "must be R1 .. R10, got '" + region + "'");
    l.region = *r;
    const auto from = e.get<std::string>("from");
    const auto f = parse_from(from);
    if (!f) {
      e.fail("from", "must be front, back, left, right or degrees in [-360, 720], got '" + from +
                         "'");
    }
    l.from_deg = *f;
    l.magnitude_Nm = e.number("magnitude_Nm", 0, 1000, 0.0);
    out.push_back(l);
  }
  return out;
}

void write_push_labels(const std::string& path, const std::vector<PushLabel>& labels) {
  std::ostringstream s;
  s << "# Pushes given while poised recorded (docs/robot-setup.md §4). t_s: seconds after the\n"
       "# recording's first cycle; loop_time_s: the loop's own time, as poise-monitor stamps it.\n"
       "pushes:\n";
  for (const PushLabel& l : labels) {
    s << "  - {recording: " << quoted(l.recording) << ", ";
    if (l.loop_time_s) {
      s << "loop_time_s: " << number_text(*l.loop_time_s);
    } else {
      s << "t_s: " << number_text(l.t_s);
    }
    s << ", region: R" << l.region << ", from: " << from_text(l.from_deg);
    if (l.magnitude_Nm > 0) s << ", magnitude_Nm: " << number_text(l.magnitude_Nm);
    s << "}\n";
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << s.str();
    out.flush();
    if (!out) throw ConfigError(path, "", "cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw ConfigError(path, "", "cannot replace it with " + tmp + ": " + ec.message());
}

std::vector<PushLabel> labels_of_recording(const std::vector<PushLabel>& all,
                                           const std::string& recording,
                                           double first_loop_time_s, double last_loop_time_s) {
  std::vector<PushLabel> out;
  for (const PushLabel& l : all) {
    if (l.recording != recording) continue;
    PushLabel r = l;
    if (l.loop_time_s) {
      if (*l.loop_time_s < first_loop_time_s || *l.loop_time_s > last_loop_time_s) {
        char span[128];
        std::snprintf(span, sizeof span, "%.3f s lies outside the loop time %.3f .. %.3f s of ",
                      *l.loop_time_s, first_loop_time_s, last_loop_time_s);
        throw ConfigError(l.file, l.field + ".loop_time_s", span + recording);
      }
      r.t_s = *l.loop_time_s - first_loop_time_s;
    }
    out.push_back(r);
  }
  return out;
}

std::optional<PushLabel> parse_typed_label(const std::string& line, std::string& error) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  if (words.size() < 2 || words.size() > 3) {
    error = "type REGION FROM [MAGNITUDE_NM], e.g. 'R1 front 5' or 'R9 left'";
    return std::nullopt;
  }
  PushLabel l;
  const auto r = parse_region(words[0]);
  if (!r) {
    error = "region '" + words[0] + "': must be R1 .. R10";
    return std::nullopt;
  }
  l.region = *r;
  const auto f = parse_from(words[1]);
  if (!f) {
    error = "from '" + words[1] + "': must be front, back, left, right or degrees";
    return std::nullopt;
  }
  l.from_deg = *f;
  if (words.size() == 3) {
    const auto m = parse_number(words[2]);
    if (!m || *m <= 0 || *m > 1000) {
      error = "magnitude '" + words[2] + "': must be N m in (0, 1000]";
      return std::nullopt;
    }
    l.magnitude_Nm = *m;
  }
  return l;
}

std::string describe(const PushLabel& l) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on "literal" + string here.
  std::string s = "R";
  s += std::to_string(l.region);
  s += " from ";
  s += from_text(l.from_deg);
  if (l.magnitude_Nm > 0) {
    s += ", ";
    s += number_text(l.magnitude_Nm);
    s += " N m";
  } else {
    s += ", no magnitude";
  }
  return s;
}

}  // namespace poise::labels
