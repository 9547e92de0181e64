#pragma once
// Reading configuration YAML with errors a user can act on. Every loader goes through this one
// reader, so that every bad field gives the same kind of message: ConfigError(file, the dotted
// field path such as "estimator.onset_Nm" or "joints[3].sign", what is wrong and what was
// found). Start-up only: it allocates and throws.
//
// A Fields is one node of one file, with its path from the document's root. Lookups of a key
// need the node to be a mapping; a node that is absent or null reads as an empty mapping, so
// that optional sections need no special case. A key whose value is null (`key:`) counts as
// absent.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "rt/config_error.hpp"

namespace poise::yaml {

// "path.key", or "key" at the root.
std::string join(std::string_view path, std::string_view key);
// "path[i]".
std::string item(std::string_view path, std::size_t i);
// %g, for ranges and values in messages.
std::string fmt(double v);

// Loads a whole file. Throws ConfigError(path, "(file)", "not found") when there is no such
// file, ConfigError(path, "line N", "malformed YAML: ...") on a syntax error.
YAML::Node load_file(const std::string& path);

namespace detail {
[[noreturn]] void wrong_type(const YAML::Node& n, const std::string& file, const std::string& field,
                             std::string_view expected);
}  // namespace detail

// n converted to T, or ConfigError(file, field, "not a number, got 'x'") and the like.
template <typename T>
T as(const YAML::Node& n, const std::string& file, const std::string& field) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    if constexpr (std::is_same_v<T, bool>) {
      detail::wrong_type(n, file, field, "true or false");
    } else if constexpr (std::is_integral_v<T>) {
      detail::wrong_type(n, file, field, "an integer");
    } else if constexpr (std::is_floating_point_v<T>) {
      detail::wrong_type(n, file, field, "a number");
    } else if constexpr (std::is_same_v<T, std::string>) {
      detail::wrong_type(n, file, field, "a string");
    } else {
      detail::wrong_type(n, file, field, "of the expected type");
    }
  }
}

class Fields {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  Fields(YAML::Node node, std::string file, std::string path = {})
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}
  // The root of a file (load_file).
  static Fields load(const std::string& file);

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  // The dotted path of a key of this mapping; the mapping's own path for an empty key.
  std::string field(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& reason) const;

  // ---- this node itself ----
  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  template <typename T>
  T value() const {
    return as<T>(node_, file_, path_);
  }
  // A finite number within [lo, hi].
  double finite(double lo = -kInf, double hi = kInf) const;

  // ---- keys of this mapping ----
  bool has(std::string_view key) const;
  YAML::Node need(std::string_view key) const;  // "is missing" when absent
  Fields at(std::string_view key) const;        // the key's node, absent or not
  Fields map(std::string_view key) const;       // a required mapping
  Fields list(std::string_view key, std::size_t min_size = 0) const;  // a required sequence
  // Throws "unknown field" for the first key not in the list: a typo must not silently keep
  // a default.
  void known(std::initializer_list<std::string_view> keys) const;
  void known(const std::vector<std::string_view>& keys) const;

  template <typename T>
  T get(std::string_view key) const {
    return as<T>(need(key), file_, field(key));
  }
  template <typename T>
  T get(std::string_view key, const T& fallback) const {
    return has(key) ? get<T>(key) : fallback;
  }
  // Leaves out unchanged when the key is absent.
  template <typename T>
  void opt(std::string_view key, T& out) const {
    if (has(key)) out = get<T>(key);
  }

  // A finite number in [lo, hi]: required, or fallback when absent (the fallback is not checked).
  double number(std::string_view key, double lo, double hi) const;
  double number(std::string_view key, double lo, double hi, double fallback) const;
  // A finite number > 0: required, or fallback when absent.
  double positive(std::string_view key) const;
  double positive(std::string_view key, double fallback) const;
  // A whole number in [lo, hi] (3 and 3.0 both read as 3). I is int unless named.
  template <typename I = int>
  I integer(std::string_view key, std::type_identity_t<I> lo, std::type_identity_t<I> hi) const {
    return static_cast<I>(whole(key, static_cast<long long>(lo), static_cast<long long>(hi)));
  }
  template <typename I = int>
  I integer(std::string_view key, std::type_identity_t<I> lo, std::type_identity_t<I> hi,
            std::type_identity_t<I> fallback) const {
    return has(key) ? integer<I>(key, lo, hi) : fallback;
  }
  // One of the options: required, or fallback when absent.
  std::string choice(std::string_view key, std::initializer_list<std::string_view> options) const;
  std::string choice(std::string_view key, std::initializer_list<std::string_view> options,
                     const std::string& fallback) const;
  // A list of exactly n finite numbers in [lo, hi].
  std::vector<double> numbers(std::string_view key, std::size_t n, double lo = -kInf,
                              double hi = kInf) const;
  // A file path, relative to this file's folder unless absolute, normalised.
  std::string file_path(std::string_view key) const;

  // ---- elements of this sequence ----
  std::size_t size() const;  // 0 unless a sequence
  Fields operator[](std::size_t i) const;

  // ---- entries of this mapping, in file order: f(key, value) ----
  template <typename F>
  void each(F&& f) const {
    if (!defined()) return;
    if (!node_.IsMap()) fail("", "must be a mapping");
    for (const auto& kv : node_) {
      const std::string key = as<std::string>(kv.first, file_, path_);
      f(key, Fields(kv.second, file_, field(key)));
    }
  }

 private:
  YAML::Node lookup(std::string_view key) const;
  long long whole(std::string_view key, long long lo, long long hi) const;

  YAML::Node node_;
  std::string file_, path_;
};

// A part's configuration names the robot description the run already loaded (from ref_file's
// robot:), not one of its own: `path` (file's field) must be the same file as `ref_path`, else a
// ConfigError naming both. One robot for every part of a run.
void require_same_robot(const std::string& file, const std::string& field, const std::string& path,
                        const std::string& ref_file, const std::string& ref_path);

}  // namespace poise::yaml
