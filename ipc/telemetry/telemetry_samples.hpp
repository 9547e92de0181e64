#pragma once
// TelemetryRecord / TelemetryEvent -> the IDL samples of the per-cycle and event topics.
// Pure copies into caller-owned, preallocated samples: no allocation (fixed-size types).
// And back, for subscribers: an event or status sample -> TelemetryEvent / ReceivedStatus.

#include <array>
#include <cstdint>

#include "ipc/telemetry/telemetry_event.hpp"
#include "ipc/telemetry/received_status.hpp"
#include "ipc/telemetry/telemetry_record.hpp"
#include "poise_telemetry.h"

namespace poise {

// The base's orientation from the record's tilt (estimators/push/tilt_orientation.hpp).
void tilt_quaternion(const TelemetryRecord& r, std::array<double, 4>& q_wxyz);

void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_Currents& s);
void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_Commands& s);
void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_Imu& s);
void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_Estimates& s);
void fill_sample(const TelemetryRecord& r, uint32_t seq, poise_telemetry_State& s);
// ring_drops / event_drops: the rings' drop counters at the time of publishing.
void fill_sample(const TelemetryRecord& r, uint32_t seq, uint64_t ring_drops, uint64_t event_drops,
                 poise_telemetry_Timing& s);
void fill_sample(const TelemetryEvent& e, uint32_t seq, poise_telemetry_Event& s);

// The inverse of fill_sample for the event topic: no allocation.
void read_sample(const poise_telemetry_Event& s, TelemetryEvent& e);
// A status sample with its strings copied out (allocates: subscribers only).
void read_sample(const poise_telemetry_Status& s, ReceivedStatus& out);

}  // namespace poise
