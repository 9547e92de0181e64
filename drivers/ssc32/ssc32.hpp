#pragma once
// The Lynxmotion SSC-32 servo controller on a serial line. The RT thread publishes its
// JointCommand into commands(); this driver's IO thread takes the latest one at a fixed
// rate, turns it into pulse widths (servo_pulse_us: the description's calibration; a NaN holds
// the channel's last pulse, as the simulated servos do) and sends one group move whose
// time equals the command period, so the SSC-32 interpolates smoothly between commands.
// Every query_every moves it also asks the pulse widths back ("QP"): the SSC-32 sends
// nothing unasked, so this is the only way to notice a dead or unplugged controller. The
// pulses read back are checked against what was sent: the SSC-32 answers with the pulse it
// outputs at that moment, which, mid-move, lies between the previous move's pulse and the
// latest one; a pulse outside that span (plus kSsc32ReadbackToleranceUs) is a mismatch (a
// reset controller, a command lost on the line, a servo on the wrong channel).

#include <cstdint>
#include <vector>

#include "drivers/io/sensor_frame.hpp"
#include "drivers/serial/counter_block.hpp"
#include "drivers/serial/serial_link.hpp"
#include "drivers/ssc32/ssc32_calibration.hpp"
#include "drivers/ssc32/ssc32_reply_parser.hpp"
#include "rt/mailbox.hpp"

namespace poise::hw {

// A servo the controller does not move but holds at a fixed pulse (arms, neck). Sent in the
// first group move after every (re)open; the SSC-32 keeps a pulse until told otherwise.
struct Ssc32Held {
  int channel = 0;
  int pulse_us = 1500;
};

struct Ssc32Config {
  std::vector<Ssc32Channel> channels;
  std::vector<Ssc32Held> held;
  double rate_hz = 50.0;  // group moves per second
  int move_time_ms = 0;   // the T of each move; 0: one command period
  int query_every = 10;   // a QP liveness query after every Nth move; 0: never
  int reply_timeout_ms = 30;
};

// QP answers in 10 µs steps (pulse / 10, truncated) and the move's start is the pulse output
// when it arrived, a few µs off the previous target: 30 µs covers both, and is 1.5° on a
// 2000 µs / 180° servo.
inline constexpr int kSsc32ReadbackToleranceUs = 30;

struct Ssc32Stats {
  uint64_t moves_sent = 0;
  // Channel values beyond the servo's pulse range. The pipeline's output limiter keeps every
  // command within the model's joint limits, which the pulse range covers: not 0 means a
  // broken invariant (the driver does not limit joints; it clamps only to what it can send).
  uint64_t clamped = 0;
  uint64_t held = 0;           // NaN channel values: the last pulse held (or none sent yet)
  uint64_t missing_joint = 0;  // a calibrated joint absent from the command
  uint64_t queries_sent = 0;
  uint64_t replies_ok = 0;
  uint64_t reply_timeouts = 0;  // a query unanswered (or answered short)
  uint64_t unexpected_bytes = 0;
  uint64_t out_of_range = 0;  // a reply byte outside 50..250
  uint64_t readback_mismatches = 0;  // replies with a pulse not between the last two sent
};

class Ssc32 final : public SerialDevice {
 public:
  explicit Ssc32(Ssc32Config config);

  // RT side is the single producer.
  rt::Mailbox<JointCommand>& commands() { return commands_; }
  Ssc32Stats stats() const { return stats_.snapshot(); }
  const Ssc32Config& config() const { return config_; }

  // SerialDevice (IO thread).
  void on_open(SerialLink& link, int64_t now_ns) override;
  void on_bytes(const uint8_t* data, std::size_t n, int64_t t_rx_ns) override;
  int64_t on_tick(SerialLink& link, int64_t now_ns) override;
  void on_close() override;

 private:
  void fold();
  void check_readback();

  Ssc32Config config_;
  std::vector<int> ch_, pw_;  // sized once
  std::vector<char> text_;
  // Per calibrated channel (config order): the pulse of the latest and of the previous move
  // (-1: none since the port opened), and their copies when the outstanding query was sent.
  std::vector<int> sent_us_, prev_us_, query_lo_us_, query_hi_us_;
  rt::Mailbox<JointCommand> commands_;
  JointCommand cmd_;
  Ssc32ReplyParser reply_;
  CounterBlock<Ssc32Stats> stats_;
  Ssc32Stats local_;
  int64_t next_move_ns_ = 0;
  int64_t query_sent_ns_ = 0;
  uint64_t moves_since_query_ = 0;
  bool send_held_ = true;
};

}  // namespace poise::hw
