#pragma once
// The subscriber side, for tools (poise-monitor, tests, campaign scripts): readers on the
// telemetry topics, a waitset to sleep on, handlers called with each sample, and per-topic
// counts of samples received and sequence gaps (the samples lost between publisher and
// subscriber). Not for the RT process: it allocates and blocks.

#include <dds/dds.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ipc/telemetry/received_status.hpp"
#include "ipc/telemetry/telemetry_event.hpp"
#include "ipc/telemetry/telemetry_topics.hpp"
#include "poise_telemetry.h"
#include "ros2_msgs.h"

namespace poise {

struct SubscriberConfig {
  uint32_t domain_id = 0;
  std::string dds_config;  // Cyclone XML; empty = Cyclone default. POISE_DDS_CONFIG overrides.
  std::string topic_prefix = "poise";
  std::string ros_ns = "poise";
  std::vector<TopicId> topics;  // empty: every native topic (not the ROS 2 ones)
  // Keep-last depth of the per-cycle readers: samples that may queue between two polls.
  uint32_t history_depth = 4096;
  uint32_t event_history = 1024;
};

struct TopicStats {
  uint64_t received = 0;      // valid samples taken
  uint64_t gaps = 0;          // sequence numbers skipped (lost samples)
  uint64_t out_of_order = 0;  // a sequence number at or below the last one (e.g. a restart)
  bool any = false;
  uint32_t first_seq = 0;
  uint32_t last_seq = 0;
  // Lost fraction of what was sent between the first and the last sample seen.
  double loss_fraction() const {
    const double total = static_cast<double>(received + gaps);
    return total > 0 ? static_cast<double>(gaps) / total : 0.0;
  }
};

struct SubscriberHandlers {
  std::function<void(const poise_telemetry_Currents&)> currents;
  std::function<void(const poise_telemetry_Commands&)> commands;
  std::function<void(const poise_telemetry_Imu&)> imu;
  std::function<void(const poise_telemetry_Estimates&)> estimates;
  std::function<void(const poise_telemetry_State&)> state;
  std::function<void(const poise_telemetry_Timing&)> timing;
  std::function<void(const poise_telemetry_Event&)> event;
  std::function<void(const poise_telemetry_Status&)> status;
  // The event and status topics decoded (read_sample in telemetry_samples.hpp), for tools
  // that want values rather than IDL samples: called after the raw handlers above.
  std::function<void(const TelemetryEvent&)> decoded_event;
  std::function<void(const ReceivedStatus&)> decoded_status;
  std::function<void(const sensor_msgs_msg_dds__JointState_&)> ros_joint_states;
  std::function<void(const sensor_msgs_msg_dds__Imu_&)> ros_imu;
  std::function<void(const sensor_msgs_msg_dds__JointState_&)> ros_external_torque;
};

class TelemetrySubscriber final {
 public:
  // Creates the participant and readers (throws DdsError).
  explicit TelemetrySubscriber(const SubscriberConfig& config);
  ~TelemetrySubscriber();
  TelemetrySubscriber(const TelemetrySubscriber&) = delete;
  TelemetrySubscriber& operator=(const TelemetrySubscriber&) = delete;
  TelemetrySubscriber(TelemetrySubscriber&&) = delete;
  TelemetrySubscriber& operator=(TelemetrySubscriber&&) = delete;

  void set_handlers(SubscriberHandlers handlers);

  // Waits up to timeout for data (or wake()), then takes every sample available on every
  // reader and calls the handlers. Returns the number of valid samples taken.
  std::size_t poll(std::chrono::milliseconds timeout);
  // Makes a poll() that is waiting (or the next one) return at once. Thread-safe.
  void wake();

  bool subscribed(TopicId id) const;
  uint32_t matched_writers(TopicId id) const;
  // Waits until every subscribed topic has a matched writer. True if they all do.
  bool wait_for_writers(std::chrono::milliseconds timeout) const;

  const TopicStats& stats(TopicId id) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace poise
