#pragma once
// The names of the codes telemetry carries (State, Event, the recordings' CycleRecord), for
// the tools that print them: the estimator's and the policy's own tables
// (estimators/push/estimate_names.hpp, policy/balance/policy_names.hpp), behind a range check
// for codes that came over the wire. The status topic publishes the same tables.

#include <cstdint>

#include "estimators/push/estimate_names.hpp"
#include "policy/balance/policy_names.hpp"

namespace poise::telemetry_names {

template <typename Enum>
constexpr const char* name(int64_t code, int count) {
  return code >= 0 && code < count ? to_string(static_cast<Enum>(code)) : "invalid";
}

constexpr const char* policy_state(int64_t c) { return name<BalanceState>(c, kBalanceStateCount); }
constexpr const char* reason(int64_t c) {
  return name<TransitionReason>(c, kTransitionReasonCount);
}
constexpr const char* region(int64_t c) { return name<PushRegion>(c, kPushRegionCount); }
constexpr const char* magnitude(int64_t c) { return name<MagnitudeClass>(c, kMagnitudeClassCount); }
constexpr const char* push_height(int64_t c) { return name<PushHeight>(c, kPushHeightCount); }
constexpr int8_t sign(int64_t v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }
constexpr const char* direction(int64_t sagittal, int64_t coronal) {
  return direction_name(sign(sagittal), sign(coronal));
}

}  // namespace poise::telemetry_names
