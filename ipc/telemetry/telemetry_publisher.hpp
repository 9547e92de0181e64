#pragma once
// The telemetry thread: drains the RT thread's record and event rings and publishes them over
// DDS. The RT side only ever calls SpscRing::try_push; everything DDS happens here, on a
// thread of its own below the loop's priority, so a slow network or a dead monitor can cost
// telemetry samples but never an RT deadline.
//
//   rt::SpscRing<TelemetryRecord> records(4096);
//   rt::SpscRing<TelemetryEvent> events(256);
//   TelemetryPublisher pub(load_telemetry_config("poised.yaml"), names, records, events);
//   pub.set_status(status);   // how the loop runs: RT privileges, rate
//   pub.start(60);            // the thread at SCHED_FIFO 60 (0: the normal scheduler)
//   ... RT loop pushes records and events ...
//   pub.stop();               // drains what is left, publishes a final status, joins
//
// Not copyable or movable: the thread refers to this object.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "ipc/telemetry/telemetry_config.hpp"
#include "ipc/telemetry/telemetry_event.hpp"
#include "ipc/telemetry/telemetry_record.hpp"
#include "ipc/telemetry/telemetry_status.hpp"
#include "ipc/telemetry/telemetry_topics.hpp"
#include "rt/rt_setup.hpp"
#include "rt/spsc_ring.hpp"

namespace poise {

struct TelemetryPublisherStats {
  uint64_t records_popped = 0;  // records taken from the ring
  uint64_t events_published = 0;
  uint64_t samples_published = 0;  // per-cycle samples written, all topics
  uint64_t write_errors = 0;       // dds_write calls that failed
  uint64_t status_published = 0;
  uint64_t paced_sleeps = 0;  // sleeps after a drain that found work (SCHED_FIFO only)
  std::array<uint64_t, kTopicCount> per_topic{};  // samples written per topic
};

class TelemetryPublisher final {
 public:
  // Creates the participant, topics and writers (throws DdsError on failure). Does not start
  // the thread. The rings must outlive the publisher; this object is their only consumer.
  // With config.enabled false it creates no DDS entity at all and its thread only drains
  // and discards. Construct it on a normal-priority, unpinned thread: Cyclone's own threads
  // (receive, timed events, garbage collection) inherit the creating thread's scheduling
  // policy and CPU affinity.
  // names label every sample from the first one on; with the ROS 2 joint-state topics on,
  // names.joint_names must not be empty (std::invalid_argument).
  TelemetryPublisher(const TelemetryConfig& config, const TelemetryNames& names,
                     rt::SpscRing<TelemetryRecord>& records, rt::SpscRing<TelemetryEvent>& events);
  ~TelemetryPublisher();  // stop()
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;
  TelemetryPublisher(TelemetryPublisher&&) = delete;
  TelemetryPublisher& operator=(TelemetryPublisher&&) = delete;

  // The telemetry thread's name (/proc/PID/task/TID/comm, top -H, ps -L).
  static constexpr const char* kThreadName = "poise-telemetry";

  // Starts the telemetry thread, named kThreadName, and returns once it has set its own
  // scheduling: SCHED_FIFO at fifo_priority (1..99), or the normal scheduler (0). Only this
  // thread changes: Cyclone's own threads, created by the constructor, keep the creator's.
  // Calling it while running does nothing.
  void start(int fifo_priority = 0);
  // The scheduling the telemetry thread runs with (and why not the one asked for), once
  // start() has returned; the default-constructed status before.
  rt::RtStatus thread_status() const;
  // Asks the thread to stop, waits for it to drain both rings and publish a final status,
  // and joins it. Safe to call more than once and when not started.
  void stop();
  bool running() const { return running_.load(std::memory_order_acquire); }

  // Not RT-safe (locks, copies strings). Published at once and then every status_period_ms.
  void set_status(const TelemetryStatus& status);

  TelemetryPublisherStats stats() const;

  // How many readers are matched to the writer of `id` (0 when the topic is not published).
  uint32_t matched_readers(TopicId id) const;
  // Waits until each of `topics` (default: every published native topic) has at least one
  // matched reader, or the timeout passes. True if they all have.
  bool wait_for_readers(std::chrono::milliseconds timeout,
                        const std::vector<TopicId>& topics = {}) const;
  // Every topic this publisher writes, the ROS 2 ones included.
  std::vector<TopicId> published_topics() const;
  const TelemetryConfig& config() const;

 private:
  struct Impl;
  void run();

  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
  rt::RtStatus thread_status_;  // written by the thread before start() returns
  std::mutex wake_mutex_;
  std::condition_variable wake_cv_;
};

}  // namespace poise
