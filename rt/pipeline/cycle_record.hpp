#pragma once
// One cycle of the pipeline, inputs and outputs, as recordings store it and replay compares
// it. Only deterministic content: no wall-clock timing, so that a replay reproduces it byte
// for byte.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "drivers/io/sensor_frame.hpp"
#include "estimators/push/estimate.hpp"
#include "policy/balance/policy_output.hpp"

namespace poise::rt {

struct CycleRecord {
  uint64_t cycle = 0;
  int64_t t_ns = 0;          // loop time (deadline) of the cycle
  SensorFrame in;            // what the driver read
  Estimate est;              // what the estimator made of it
  PolicyOutput pol;          // what the policy asked for
  uint32_t safe_reasons = 0; // SafeReason bits; non-zero: the safe stance was commanded
  uint32_t health = 0;       // SensorHealth bits (what the frame hid: frozen values, a limp servo)
  JointCommand cmd;          // what went to the servos (after the limiter)
};

static_assert(std::is_trivially_copyable_v<CycleRecord>);

// The outputs of a cycle (what replay must reproduce): everything after `in`.
inline constexpr std::size_t kCycleRecordOutputOffset = offsetof(CycleRecord, est);

}  // namespace poise::rt
