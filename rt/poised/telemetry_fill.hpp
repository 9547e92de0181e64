#pragma once
// Turns a cycle's CycleRecord into the telemetry thread's TelemetryRecord, and the cycle's
// happenings (a push detected, a policy transition, safe mode entered or left) into
// TelemetryEvents. Runs on the RT thread: fixed-size copies only.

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
  // RT-safe. True (and ev filled) when this cycle has an event to publish; at most one a cycle,
  // in order of importance: safe mode, push classified, push onset, policy transition.
  bool event(const rt::CycleRecord& rec, TelemetryEvent& ev);

 private:
  int64_t prev_woke_ns_ = 0;
  uint32_t prev_safe_ = 0;
  PushRegion prev_region_ = PushRegion::kNone;
};

}  // namespace poise
