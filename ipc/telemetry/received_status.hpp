#pragma once
// A poise/status sample as a subscriber receives it: the controller's TelemetryStatus and
// TelemetryNames, the names of the codes the per-cycle topics carry, and the publisher's
// counters at the time of publishing (read_sample in telemetry_samples.hpp).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_status.hpp"
#include "ipc/telemetry/telemetry_topics.hpp"

namespace poise {

struct ReceivedStatus : TelemetryStatus, TelemetryNames {
  // Indexed by the code: State.policy_state, State.policy_reason, State.region, ...
  std::vector<std::string> policy_state_names, transition_reason_names, region_names,
      magnitude_names, push_height_names;
  int64_t t_ns = 0;  // CLOCK_MONOTONIC of the publisher
  uint64_t status_seq = 0;
  uint64_t records_popped = 0;
  uint64_t ring_drops = 0, event_drops = 0;             // the rings' drop counters
  uint64_t samples_published = 0;                       // per-cycle samples, every topic
  std::array<uint64_t, kTopicCount> topic_published{};  // per TopicId
  bool final_status = false;                            // the publisher has stopped
};

}  // namespace poise
