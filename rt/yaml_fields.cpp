#include "rt/yaml_fields.hpp"

#include <cstdio>
#include <filesystem>

namespace poise::yaml {

std::string join(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  if (key.empty()) return std::string(path);
  std::string s(path);
  s += '.';
  s += key;
  return s;
}

std::string item(std::string_view path, std::size_t i) {
  return std::string(path) + "[" + std::to_string(i) + "]";
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

YAML::Node load_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ConfigError(path, "(file)", "not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path, "line " + std::to_string(e.mark.line + 1), "malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "(file)", std::string("cannot read: ") + e.what());
  }
}

namespace detail {

void wrong_type(const YAML::Node& n, const std::string& file, const std::string& field,
                std::string_view expected) {
  std::string reason = "not " + std::string(expected);
  if (n.IsScalar()) {
    reason += ", got '" + n.Scalar() + "'";
  } else if (n.IsSequence()) {
    reason += ", got a list";
  } else if (n.IsMap()) {
    reason += ", got a mapping";
  }
  throw ConfigError(file, field, reason);
}

}  // namespace detail

Fields Fields::load(const std::string& file) { return Fields(load_file(file), file); }

std::string Fields::field(std::string_view key) const { return join(path_, key); }

void Fields::fail(std::string_view key, const std::string& reason) const {
  throw ConfigError(file_, field(key), reason);
}

double Fields::finite(double lo, double hi) const {
  const double v = value<double>();
  if (!std::isfinite(v)) throw ConfigError(file_, path_, "not finite");
  if (v < lo || v > hi) {
    throw ConfigError(file_, path_, "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
  }
  return v;
}

YAML::Node Fields::lookup(std::string_view key) const {
  if (!defined()) return YAML::Node(YAML::NodeType::Undefined);
  if (!node_.IsMap()) fail("", "must be a mapping");
  const YAML::Node& n = node_;  // the const operator[] does not insert the key
  return n[std::string(key)];
}

bool Fields::has(std::string_view key) const {
  const YAML::Node n = lookup(key);
  return n.IsDefined() && !n.IsNull();
}

YAML::Node Fields::need(std::string_view key) const {
  if (!has(key)) fail(key, "is missing");
  return lookup(key);
}

Fields Fields::at(std::string_view key) const { return Fields(lookup(key), file_, field(key)); }

Fields Fields::map(std::string_view key) const {
  const YAML::Node n = need(key);
  if (!n.IsMap()) fail(key, "must be a mapping");
  return Fields(n, file_, field(key));
}

Fields Fields::list(std::string_view key, std::size_t min_size) const {
  const YAML::Node n = need(key);
  if (!n.IsSequence()) fail(key, "must be a list");
  if (n.size() < min_size) {
    fail(key, min_size == 1 ? std::string("must not be empty")
                            : "must list at least " + std::to_string(min_size) + " entries");
  }
  return Fields(n, file_, field(key));
}

namespace {

template <typename Keys>
void check_known(const Fields& f, const Keys& keys) {
  f.each([&](const std::string& key, const Fields&) {
    for (std::string_view k : keys)
      if (key == k) return;
    f.fail(key, "unknown field");
  });
}

}  // namespace

void Fields::known(std::initializer_list<std::string_view> keys) const { check_known(*this, keys); }

void Fields::known(const std::vector<std::string_view>& keys) const { check_known(*this, keys); }

double Fields::number(std::string_view key, double lo, double hi) const {
  return Fields(need(key), file_, field(key)).finite(lo, hi);
}

double Fields::number(std::string_view key, double lo, double hi, double fallback) const {
  return has(key) ? number(key, lo, hi) : fallback;
}

double Fields::positive(std::string_view key) const {
  const double v = number(key, -kInf, kInf);
  if (!(v > 0)) fail(key, "must be positive, got " + fmt(v));
  return v;
}

double Fields::positive(std::string_view key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

long long Fields::whole(std::string_view key, long long lo, long long hi) const {
  const YAML::Node n = need(key);
  long long v = 0;
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    // 3.0 is a whole number too; 2.5 and words are not.
    double d = 0;
    try {
      d = n.as<double>();
    } catch (const YAML::Exception&) {
      detail::wrong_type(n, file_, field(key), "an integer");
    }
    if (!std::isfinite(d) || d != std::floor(d) || std::abs(d) > 9e15) {
      detail::wrong_type(n, file_, field(key), "an integer");
    }
    v = static_cast<long long>(d);
  }
  if (v < lo || v > hi) {
    fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
  }
  return v;
}

std::string Fields::choice(std::string_view key,
                           std::initializer_list<std::string_view> options) const {
  const auto v = get<std::string>(key);
  std::string list;
  for (std::string_view o : options) {
    if (v == o) return v;
    list += (list.empty() ? "" : ", ") + std::string(o);
  }
  fail(key, "must be one of " + list + ", got '" + v + "'");
}

std::string Fields::choice(std::string_view key, std::initializer_list<std::string_view> options,
                           const std::string& fallback) const {
  return has(key) ? choice(key, options) : fallback;
}

std::vector<double> Fields::numbers(std::string_view key, std::size_t n, double lo,
                                    double hi) const {
  const YAML::Node list = need(key);
  if (!list.IsSequence() || list.size() != n) {
    fail(key, "must be a list of " + std::to_string(n) + (n == 1 ? " number" : " numbers"));
  }
  const Fields l(list, file_, field(key));
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = l[i].finite(lo, hi);
  return v;
}

std::string Fields::file_path(std::string_view key) const {
  const std::filesystem::path dir = std::filesystem::path(file_).parent_path();
  return (dir / get<std::string>(key)).lexically_normal().string();
}

std::size_t Fields::size() const { return node_.IsSequence() ? node_.size() : 0; }

Fields Fields::operator[](std::size_t i) const {
  const YAML::Node& n = node_;
  return Fields(n[i], file_, item(path_, i));
}

void require_same_robot(const std::string& file, const std::string& field, const std::string& path,
                        const std::string& ref_file, const std::string& ref_path) {
  std::error_code ec1, ec2;
  const std::filesystem::path a = std::filesystem::weakly_canonical(path, ec1);
  const std::filesystem::path b = std::filesystem::weakly_canonical(ref_path, ec2);
  if (ec1 || ec2 || a != b) {
    throw ConfigError(file, field,
                      "names " + path + ", but the run's robot is " + ref_path + " (" + ref_file +
                          "'s robot:): every part of a run reads the one robot description");
  }
}

}  // namespace poise::yaml
