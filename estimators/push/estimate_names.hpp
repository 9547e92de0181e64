#pragma once
// The estimator's names for what it classifies: push region, magnitude class and direction of
// the fall. The one table of each, for the report, telemetry's readers, the exporter and the
// plots. Header-only so that tools need no estimator library to print them.

#include <cstdint>
#include <string_view>

#include "estimators/push/estimate.hpp"

namespace poise {

inline constexpr const char* to_string(PushRegion r) {
  constexpr const char* kNames[] = {"none", "R1", "R2", "R3", "R4", "R5",
                                    "R6",   "R7", "R8", "R9", "R10"};
  const auto i = static_cast<unsigned>(r);
  return i < sizeof kNames / sizeof kNames[0] ? kNames[i] : "invalid";
}

inline constexpr const char* to_string(MagnitudeClass m) {
  switch (m) {
    case MagnitudeClass::kNone:
      return "none";
    case MagnitudeClass::kSoft:
      return "soft";
    case MagnitudeClass::kMedium:
      return "medium";
    case MagnitudeClass::kHard:
      return "hard";
  }
  return "invalid";
}

// Estimate::sagittal_dir (+1 forwards, −1 backwards) and coronal_dir (+1 left, −1 right).
inline constexpr const char* sagittal_direction_name(int8_t d) {
  return d > 0 ? "falling_forward" : d < 0 ? "falling_backward" : "none";
}
inline constexpr const char* coronal_direction_name(int8_t d) {
  return d > 0 ? "falling_left" : d < 0 ? "falling_right" : "none";
}

// Both planes in one name: "falling_forward", "falling_backward+falling_left", "none".
inline constexpr const char* direction_name(int8_t sagittal, int8_t coronal) {
  constexpr const char* kNames[3][3] = {
      {"falling_backward+falling_right", "falling_backward", "falling_backward+falling_left"},
      {"falling_right", "none", "falling_left"},
      {"falling_forward+falling_right", "falling_forward", "falling_forward+falling_left"}};
  const int s = sagittal > 0 ? 2 : sagittal < 0 ? 0 : 1;
  const int c = coronal > 0 ? 2 : coronal < 0 ? 0 : 1;
  return kNames[s][c];
}

// How many codes each enum has: the name tables above end there.
inline constexpr int kPushRegionCount = 11;
static_assert(std::string_view(to_string(PushRegion{kPushRegionCount - 1})) != "invalid");
static_assert(std::string_view(to_string(PushRegion{kPushRegionCount})) == "invalid");
inline constexpr int kMagnitudeClassCount = 4;
static_assert(std::string_view(to_string(MagnitudeClass{kMagnitudeClassCount - 1})) != "invalid");
static_assert(std::string_view(to_string(MagnitudeClass{kMagnitudeClassCount})) == "invalid");

}  // namespace poise
