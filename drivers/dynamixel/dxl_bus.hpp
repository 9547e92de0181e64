#pragma once
// A chain of Dynamixel X-series servos (Protocol 2.0) on one serial bus (a U2D2 or similar
// adapter with automatic direction control). Each cycle, on the IO thread: a sync write of
// the goal positions of the latest JointCommand (if a new one arrived), then a sync read of
// present current, velocity and position (addresses 126..135, one read for all three), and
// the status packets of all servos are collected. When every servo has answered, one
// JointFeedback (signed currents, measured angles) is published to the RT side.

#include <cstdint>
#include <vector>

#include "drivers/dynamixel/dxl_protocol.hpp"
#include "drivers/io/sensor_frame.hpp"
#include "drivers/serial/counter_block.hpp"
#include "drivers/serial/serial_link.hpp"
#include "rt/mailbox.hpp"

namespace poise::hw {

struct DxlJoint {
  int joint = 0;                       // index into q_rad / current_A (description order)
  uint8_t id = 1;                      // servo ID on the bus
  int32_t zero_ticks = 2048;           // Present Position at q = 0 (2048: the horn's centre)
  int direction = 1;                   // +1 or -1: servo sense relative to the joint axis
  double current_A_per_lsb = 0.00269;  // XM430: 2.69 mA; XH430: 1.34 mA (see e-manual)
  double q_min_rad = -3.0;
  double q_max_rad = 3.0;
};

struct DxlConfig {
  std::vector<DxlJoint> joints;
  double rate_hz = 100.0;      // sync-read cycles per second
  int reply_timeout_ms = 8;    // all status packets of one cycle must be in by then
  bool torque_on_open = true;  // write Torque Enable = 1 to every servo after (re)open
};

struct DxlStats {
  uint64_t cycles = 0;         // sync reads sent
  uint64_t feedback_ok = 0;    // cycles where every servo answered
  uint64_t goal_writes = 0;    // sync writes of goal position sent
  // Goal angles clamped to the joint limits (the description's, which the pipeline's output
  // limiter applies first: not 0 means a broken invariant).
  uint64_t clamped = 0;
  // NaN (or absent) goal angles: the last goal held, as every servo driver does (drivers/io/
  // servo_pulse.hpp says why); before any goal, the present position.
  uint64_t held = 0;
  uint64_t timeouts = 0;       // cycles where some servo did not answer in time
  uint64_t status_errors = 0;  // status packets with a non-zero error byte
  uint64_t unexpected = 0;     // packets from an unknown ID, duplicates, wrong length/type
  uint64_t garbage_bytes = 0;
  uint64_t bad_length = 0;
  uint64_t crc_errors = 0;
  uint64_t bad_stuffing = 0;
};

// Register decoding for the sync-read block 126..135 (little-endian): current int16,
// velocity int32, position int32. RT-safe.
struct DxlPresent {
  int16_t current_raw = 0;
  int32_t velocity_raw = 0;
  int32_t position_ticks = 0;
};
inline constexpr uint16_t kDxlReadAddr = dxl::kAddrPresentCurrent;
inline constexpr uint16_t kDxlReadLen = 10;
DxlPresent decode_present(const uint8_t* data);
double ticks_to_rad(const DxlJoint& j, int32_t ticks);
// q_rad finite (a NaN is the caller's to hold).
int32_t rad_to_ticks(const DxlJoint& j, double q_rad, bool& clamped);

class DxlBus final : public SerialDevice {
 public:
  explicit DxlBus(DxlConfig config);

  rt::Mailbox<JointCommand>& commands() { return commands_; }   // RT side produces
  rt::Mailbox<JointFeedback>& feedback() { return feedback_; }  // RT side consumes
  DxlStats stats() const { return stats_.snapshot(); }

  void on_open(SerialLink& link, int64_t now_ns) override;
  void on_bytes(const uint8_t* data, std::size_t n, int64_t t_rx_ns) override;
  int64_t on_tick(SerialLink& link, int64_t now_ns) override;
  void on_close() override;

 private:
  void fold();
  void end_cycle();

  DxlConfig config_;
  std::vector<uint8_t> ids_, tx_, goal_data_;
  std::vector<bool> answered_;
  std::vector<int32_t> goal_ticks_;  // per servo: the last goal written, else the present
  std::vector<bool> have_goal_;      // position once read; false: nothing to hold yet
  rt::Mailbox<JointCommand> commands_;
  rt::Mailbox<JointFeedback> feedback_;
  JointCommand cmd_;
  JointFeedback fb_;
  dxl::PacketParser parser_;
  CounterBlock<DxlStats> stats_;
  DxlStats local_;
  bool awaiting_ = false;
  int n_answered_ = 0;
  int64_t cycle_sent_ns_ = 0;
  int64_t next_cycle_ns_ = 0;
  int64_t last_rx_ns_ = 0;
};

}  // namespace poise::hw
