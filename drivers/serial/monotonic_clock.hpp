#pragma once
// The clock that stamps every received sample. It is the loop's clock (CLOCK_MONOTONIC), so
// a sample's age is simply loop time minus t_rx_ns.

#include <cstdint>
#include <ctime>

namespace poise::hw {

// RT-safe (vDSO, no system call on Linux x86-64 and arm64).
inline int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace poise::hw
