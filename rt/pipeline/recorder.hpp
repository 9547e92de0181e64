#pragma once
// Writes CycleRecords to a recording file from a non-RT thread. The RT thread only pushes into
// an SpscRing; the writer drains it. In real time a full ring drops (counted); with a virtual
// clock (lockstep simulation, replay) nothing may be lost, so push_or_wait() waits for room —
// there is no deadline to miss there.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "rt/pipeline/recording_format.hpp"
#include "rt/spsc_ring.hpp"

namespace poise::rt {

class Recorder final {
 public:
  // Not RT-safe: opens the file (ConfigError if it cannot), writes the header.
  Recorder(const std::string& path, const RecordingHeader& header, std::size_t ring_capacity);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void start();
  // Drains what is left, flushes and closes. Returns false if a write failed.
  bool stop();

  // RT-safe: false (and counted) if the ring is full.
  bool push(const CycleRecord& r) { return ring_.try_push(r); }
  // For virtual-clock runs only: yields until there is room. Never loses a record.
  void push_or_wait(const CycleRecord& r) {
    while (!ring_.try_push(r)) std::this_thread::yield();
  }

  uint64_t dropped() const { return ring_.dropped(); }
  uint64_t written() const { return written_.load(std::memory_order_relaxed); }

 private:
  void run();

  std::string path_;
  std::FILE* file_ = nullptr;
  SpscRing<CycleRecord> ring_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> written_{0};
  bool write_failed_ = false;
  std::thread thread_;
};

}  // namespace poise::rt
