#pragma once
// Writes CycleRecords to a recording file from a non-RT thread. The RT thread only pushes into
// an SpscRing; the writer drains it. In real time a full ring drops (counted); with a virtual
// clock (lockstep simulation, replay) nothing may be lost, so push_or_wait() waits for room —
// there is no deadline to miss there.
//
// A recording must survive the robot losing power. The writer hands what it has to the kernel
// and syncs it to the disk (fdatasync) at least every flush period, so a cut (power loss,
// kill -9) loses at most that much; the reader (read_recording) keeps every whole record of a
// file cut mid-record. A write that fails (a full disk) is counted with its reason and the
// file is cut back to its last whole record; the writer goes on draining the ring, so the loop
// is never held up by the disk.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "rt/pipeline/recording_format.hpp"
#include "rt/spsc_ring.hpp"

namespace poise::rt {

struct RecorderStats {
  uint64_t written = 0;        // records on disk
  uint64_t write_errors = 0;   // failed writes (each may lose a batch of records)
  uint64_t records_lost = 0;   // records a failed write did not store
  int first_errno = 0;         // the first failed write's reason (0: none)
};

class Recorder final {
 public:
  // Not RT-safe: opens the file (ConfigError if it cannot), writes the header.
  Recorder(const std::string& path, const RecordingHeader& header, std::size_t ring_capacity,
           std::chrono::milliseconds flush_period = std::chrono::milliseconds(100));
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void start();
  // Drains what is left, syncs and closes. Returns false if any write failed.
  bool stop();

  // RT-safe: false (and counted) if the ring is full.
  bool push(const CycleRecord& r) { return ring_.try_push(r); }
  // For virtual-clock runs only: yields until there is room. Never loses a record.
  void push_or_wait(const CycleRecord& r) {
    while (!ring_.try_push(r)) std::this_thread::yield();
  }

  uint64_t dropped() const { return ring_.dropped(); }
  uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  RecorderStats stats() const;  // after stop()
  std::chrono::milliseconds flush_period() const { return flush_period_; }

 private:
  void run();
  void write_out();  // the batch to the file; on failure count it and cut back
  void sync();

  std::string path_;
  int fd_ = -1;
  SpscRing<CycleRecord> ring_;
  std::chrono::milliseconds flush_period_;
  std::vector<CycleRecord> batch_;  // the writer's buffer (not RT: allocated once)
  std::size_t batch_n_ = 0;
  RecordingHeader header_;
  bool header_done_ = false;  // the header is on disk (a failed one is tried again first)
  uint64_t good_bytes_ = 0;   // file length up to the last whole record written
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> written_{0};
  RecorderStats stats_;
  std::thread thread_;
};

}  // namespace poise::rt
