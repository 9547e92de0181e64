#include "rt/cli_args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "rt/config_error.hpp"

namespace poise {
namespace {
const char* const kSource = "command line";

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}
}

CliArgs::CliArgs(int argc, const char* const* argv, const CliSpec& spec)
    : CliArgs(std::vector<std::string>(argv + (argc > 0 ? 1 : 0), argv + (argc > 0 ? argc : 0)),
              spec) {}

CliArgs::CliArgs(const std::vector<std::string>& args, const CliSpec& spec) {
  const std::size_t n = args.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      switches_seen_.insert("--help");
    } else if (spec.switches.count(a)) {
      switches_seen_.insert(a);
    } else if (spec.valued.count(a)) {
      if (i + 1 >= n) throw ConfigError(kSource, a, "needs a value");
      values_.emplace(a, args[++i]);
    } else if (spec.lists.count(a)) {
      const std::size_t first = i + 1;
      while (i + 1 < n && args[i + 1].rfind("--", 0) != 0) values_.emplace(a, args[++i]);
      if (i < first) throw ConfigError(kSource, a, "needs at least one value");
    } else if (a.size() > 1 && a[0] == '-') {
      throw ConfigError(kSource, a, "unknown flag (see --help)");
    } else if (spec.positionals) {
      positionals_.push_back(a);
    } else {
      throw ConfigError(kSource, a, "unexpected argument (see --help)");
    }
  }
}

bool CliArgs::has(const std::string& flag) const {
  return switches_seen_.count(flag) > 0 || values_.count(flag) > 0;
}

std::string CliArgs::str(const std::string& flag, const std::string& fallback) const {
  auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

std::string CliArgs::required(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) throw ConfigError(kSource, flag, "is required");
  return it->second;
}

std::vector<std::string> CliArgs::all(const std::string& flag) const {
  std::vector<std::string> out;
  auto [lo, hi] = values_.equal_range(flag);
  for (auto it = lo; it != hi; ++it) out.push_back(it->second);
  return out;
}

std::vector<std::string> CliArgs::list(const std::string& flag) const {
  std::vector<std::string> out;
  for (const std::string& v : all(flag)) {
    std::size_t start = 0;
    while (start <= v.size()) {
      const std::size_t comma = std::min(v.find(',', start), v.size());
      if (comma > start) out.push_back(v.substr(start, comma - start));
      start = comma + 1;
    }
  }
  return out;
}

double CliArgs::real(const std::string& flag, double fallback, double lo, double hi) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& v = it->second;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno != 0 || !std::isfinite(x)) {
    throw ConfigError(kSource, flag, "'" + v + "' is not a number");
  }
  if (x < lo || x > hi) {
    throw ConfigError(kSource, flag,
                      v + " is out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
  }
  return x;
}

int64_t CliArgs::integer(const std::string& flag, int64_t fallback, int64_t lo,
                         int64_t hi) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& v = it->second;
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0) {
    throw ConfigError(kSource, flag, "'" + v + "' is not an integer");
  }
  if (x < lo || x > hi) {
    throw ConfigError(kSource, flag,
                      v + " is out of range [" + std::to_string(lo) + ", " +
                          std::to_string(hi) + "]");
  }
  return x;
}

int run_program(const char* program, int (*run)(int argc, char** argv), int argc, char** argv,
                bool report) {
  try {
    return run(argc, argv);
  } catch (const ConfigError& e) {
    if (report) std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    if (report) std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitRuntime;
  }
}

}  // namespace poise
