#pragma once
// Turns a cycle's CycleRecord into the telemetry thread's TelemetryRecord, and the cycle's
// happenings (a push detected, a policy transition, safe mode entered or left) into
// TelemetryEvents. Runs on the RT thread: fixed-size copies only.

#include <array>

#include "ipc/telemetry/telemetry_event.hpp"
#include "ipc/telemetry/telemetry_record.hpp"
#include "rt/pipeline/cycle_record.hpp"
#include "rt/fixed_rate_loop.hpp"

namespace poise {

class TelemetryFill final {
 public:
  // RT-safe.
  void record(const rt::CycleRecord& rec, const rt::CycleInfo& c, const rt::LoopStats& stats,
              uint32_t safe_reasons, TelemetryRecord& out);
  // Each kind that can happen in one cycle: safe mode entered or left, push onset, push
  // classified, policy transition.
  static constexpr int kMaxEvents = 4;
  // RT-safe. Fills out[0..n) with this cycle's events (safe mode, push onset, push
  // classified, policy transition, in that order) and returns n.
  int events(const rt::CycleRecord& rec, std::array<TelemetryEvent, kMaxEvents>& out);

 private:
  int64_t prev_woke_ns_ = 0;
  uint32_t prev_safe_ = 0;
  PushRegion prev_region_ = PushRegion::kNone;
};

}  // namespace poise
