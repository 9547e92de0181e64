#pragma once
// poise-ga's flag values: the whole text must be a number of type T, else
// ConfigError("command line", flag, reason), which main turns into exit code 2. Ranges are
// checked by each command, which knows them.

#include <charconv>
#include <string>
#include <system_error>

#include "rt/config_error.hpp"

namespace poise::ga {

template <typename T>
T parse_number(const std::string& flag, const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) {
    throw ConfigError("command line", flag, "'" + text + "' is not a valid number");
  }
  return value;
}

}  // namespace poise::ga
