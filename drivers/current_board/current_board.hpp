#pragma once
// The Arduino Mega current-sense board on a serial line (docs/method.md §3), both protocols: legacy
// (poll with '?', one ASCII line back) and framed (the board streams CRC-checked frames at
// its own fixed rate, and the serial IMU's frames with them).
//
// All of it runs on the SerialLink's IO thread. Results go to the RT side only through
// latest-value mailboxes: currents() and imu(). A rejected frame republishes the last good
// sample with kSampleCorrupt (or kSampleOutOfRange) set and its old reception time, so the
// consumer keeps a value that ages into kSampleStale; a silent board publishes nothing.

#include <cstdint>
#include <string>

#include "drivers/current_board/framed_parser.hpp"
#include "drivers/current_board/legacy_parser.hpp"
#include "drivers/io/sensor_frame.hpp"
#include "drivers/serial/counter_block.hpp"
#include "drivers/serial/serial_link.hpp"
#include "rt/mailbox.hpp"

namespace poise::hw {

enum class BoardProtocolKind { kLegacy, kFramed };

struct CurrentBoardConfig {
  int n_channels = 11;
  BoardProtocolKind protocol = BoardProtocolKind::kFramed;
  double poll_hz = 100.0;        // legacy: how often to send '?'
  int response_timeout_ms = 20;  // legacy: a poll unanswered this long is a timeout
  int silence_timeout_ms = 100;  // framed: no byte this long is a timeout; 'F' is resent
};

// Every counter the driver keeps (parser causes and driver-level events).
struct CurrentBoardStats {
  uint64_t samples = 0;      // current readings published
  uint64_t imu_samples = 0;  // serial IMU readings published
  uint64_t polls = 0;        // legacy '?' sent
  uint64_t timeouts = 0;     // legacy poll unanswered / framed line silent
  uint64_t bad_digit = 0;
  uint64_t truncated = 0;
  uint64_t overlong = 0;
  uint64_t out_of_range = 0;
  uint64_t garbage_bytes = 0;
  uint64_t bad_header = 0;
  uint64_t crc_errors = 0;
  uint64_t channel_mismatch = 0;
  uint64_t seq_gaps = 0;
};

class CurrentBoard final : public SerialDevice {
 public:
  explicit CurrentBoard(const CurrentBoardConfig& config);

  // RT side (the single consumer of each).
  rt::Mailbox<CurrentCounts>& currents() { return currents_; }
  rt::Mailbox<ImuReading>& imu() { return imu_; }
  // Any thread.
  CurrentBoardStats stats() const { return stats_.snapshot(); }
  const CurrentBoardConfig& config() const { return config_; }

  // SerialDevice (IO thread).
  void on_open(SerialLink& link, int64_t now_ns) override;
  void on_bytes(const uint8_t* data, std::size_t n, int64_t t_rx_ns) override;
  int64_t on_tick(SerialLink& link, int64_t now_ns) override;
  void on_close() override;

 private:
  class Sink;
  void publish_counts(const CurrentCounts& c, int64_t t_rx_ns);
  void publish_reject(uint32_t flag);
  void fold_parser_stats();

  CurrentBoardConfig config_;
  LegacyParser legacy_;
  FramedParser framed_;
  rt::Mailbox<CurrentCounts> currents_;
  rt::Mailbox<ImuReading> imu_;
  CounterBlock<CurrentBoardStats> stats_;
  CurrentBoardStats local_;  // IO thread's running totals, stored into stats_
  CurrentCounts last_good_;
  bool have_good_ = false;
  uint32_t rx_lines_ = 0;
  // legacy polling
  bool awaiting_ = false;
  int64_t poll_sent_ns_ = 0;
  int64_t next_poll_ns_ = 0;
  // framed silence detection
  int64_t last_rx_ns_ = 0;
  bool send_start_ = false;
  int64_t t_rx_current_ = 0;  // reception time of the bytes being parsed
};

}  // namespace poise::hw
