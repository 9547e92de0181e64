// The board's real firmware image (build/firmware/poise-current-board.elf) in simavr's
// ATmega2560, read by the host's own parsers. Simulated time runs as fast as the host allows
// (AvrBoard::run_for), so every figure here is in the board's clock and deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "drivers/current_board/framed_parser.hpp"
#include "drivers/current_board/legacy_parser.hpp"
#include "drivers/firmware/imu_registers.hpp"
#include "tools/avr_board/avr_board.hpp"

namespace poise::avr {
namespace {

namespace imu = poise::fw::imu;
constexpr int kChannels = 11;
constexpr uint64_t kMs = 1'000'000;

// Channel c reads count 61 + 71·c (0.3 .. 3.8 V): its input is the middle of that count's
// step (the datasheet's transfer, floor(V · 1024 / 5 V)).
uint16_t expected_count(int c) { return static_cast<uint16_t>(61 + 71 * c); }
double centre_V(uint16_t count) { return (count + 0.5) * 5.0 / 1024.0; }

AvrBoardConfig config(bool imu_present = true) {
  AvrBoardConfig cfg;
  cfg.elf = POISE_FIRMWARE_ELF;
  cfg.imu_present = imu_present;
  cfg.log_tx = true;
  return cfg;
}

void set_inputs(AvrBoard& b) {
  for (int c = 0; c < kChannels; ++c) b.set_input_V(c, centre_V(expected_count(c)));
}

std::vector<uint8_t> bytes_since(const std::vector<TxByte>& log, uint64_t t_ns) {
  std::vector<uint8_t> out;
  for (const TxByte& b : log) {
    if (b.t_ns >= t_ns) out.push_back(b.byte);
  }
  return out;
}

struct Collected : hw::FramedSink {
  std::vector<CurrentCounts> currents;
  std::vector<hw::RawImuFrame> imu;
  void on_currents(const CurrentCounts& c) override { currents.push_back(c); }
  void on_imu(const hw::RawImuFrame& f) override { imu.push_back(f); }
};

// Simulated time of each current frame's first byte (sync A5 5A, type 01).
std::vector<uint64_t> current_frame_times(const std::vector<TxByte>& log) {
  std::vector<uint64_t> t;
  for (std::size_t i = 0; i + 2 < log.size(); ++i) {
    if (log[i].byte == 0xA5 && log[i + 1].byte == 0x5A && log[i + 2].byte == 0x01) {
      t.push_back(log[i].t_ns);
    }
  }
  return t;
}

TEST(AvrBoard, legacy_reply_carries_all_eleven_channels) {
  AvrBoard b(config());
  set_inputs(b);
  b.run_for(20 * kMs);  // boot and two 5.7 ms sweeps
  const uint64_t t_ask = b.sim_ns();
  b.send({'?'});
  b.run_for(10 * kMs);  // 46 bytes take 4 ms
  const std::vector<uint8_t> reply = bytes_since(b.tx_log(), t_ask);
  ASSERT_EQ(reply.size(), 46u);
  hw::LegacyParser parser(kChannels);
  CurrentCounts out;
  hw::LegacyParser::Result r = hw::LegacyParser::Result::kNone;
  for (uint8_t byte : reply) r = parser.push(byte, out);
  ASSERT_EQ(r, hw::LegacyParser::Result::kLine);
  for (int c = 0; c < kChannels; ++c)
    EXPECT_EQ(out.counts[c], expected_count(c)) << "channel " << c;
  const AvrBoardStats s = b.stats();
  for (int c = 0; c < kChannels; ++c) EXPECT_GT(s.conversions[c], 0u) << "channel " << c;
  for (int c = kChannels; c < kAdcInputs; ++c) EXPECT_EQ(s.conversions[c], 0u) << "channel " << c;
  EXPECT_FALSE(s.crashed);
}

// simavr 1.6 keeps eight ADC input values: through its own input IRQs ADC8..10 read 0 —
// although the firmware selects them (MUX5 set for exactly those conversions).
TEST(AvrBoard, high_channels_read_zero_in_plain_simavr_though_the_firmware_sets_mux_5) {
  AvrBoardConfig cfg = config();
  cfg.serve_high_adc = false;
  AvrBoard b(cfg);
  set_inputs(b);
  b.run_for(20 * kMs);
  const uint64_t t_ask = b.sim_ns();
  b.send({'?'});
  b.run_for(10 * kMs);
  hw::LegacyParser parser(kChannels);
  CurrentCounts out;
  hw::LegacyParser::Result r = hw::LegacyParser::Result::kNone;
  for (uint8_t byte : bytes_since(b.tx_log(), t_ask)) r = parser.push(byte, out);
  ASSERT_EQ(r, hw::LegacyParser::Result::kLine);
  for (int c = 0; c < 8; ++c) EXPECT_EQ(out.counts[c], expected_count(c)) << "channel " << c;
  for (int c = 8; c < kChannels; ++c) EXPECT_EQ(out.counts[c], 0) << "channel " << c;
  const AvrBoardStats s = b.stats();
  const uint64_t high = s.conversions[8] + s.conversions[9] + s.conversions[10];
  EXPECT_GT(high, 0u);
  EXPECT_EQ(s.mux5_conversions, high);  // MUX5 set for ADC8..10, and only for them
}

// simavr 1.6's TWI master leaves TWINT set when the firmware writes it as one and reports an
// SLA+W's acknowledge with the data-byte code; the firmware, written to the datasheet, then
// never finds the chips. With the harness's corrections (every other test) it does.
TEST(AvrBoard, plain_simavr_twi_status_hides_the_chips_from_datasheet_firmware) {
  AvrBoardConfig cfg = config(/*imu_present=*/true);
  cfg.twi_addr_status = false;
  AvrBoard b(cfg);
  b.run_for(20 * kMs);
  b.send({'F'});
  b.run_for(100 * kMs);
  const ImuRegisters regs = b.imu_registers();
  EXPECT_EQ(regs.adxl[imu::kAdxlPowerCtl], 0);  // never configured
  EXPECT_EQ(b.stats().imu_data_reads, 0u);
  hw::FramedParser parser(kChannels);
  Collected got;
  for (const TxByte& t : b.tx_log()) parser.push(t.byte, got);
  EXPECT_GE(got.currents.size(), 9u);
  EXPECT_TRUE(got.imu.empty());
}

TEST(AvrBoard, streams_frames_at_100_hz_with_good_crc_and_sequence) {
  AvrBoard b(config(/*imu_present=*/false));
  set_inputs(b);
  b.run_for(20 * kMs);
  const uint64_t t_start = b.sim_ns();
  b.send({'F'});
  b.run_for(1005 * kMs);
  const std::vector<TxByte> log = b.tx_log();
  hw::FramedParser parser(kChannels);
  Collected got;
  for (uint8_t byte : bytes_since(log, t_start)) parser.push(byte, got);
  const hw::FramedParserStats& ps = parser.stats();
  EXPECT_EQ(ps.crc_errors + ps.bad_header + ps.garbage_bytes + ps.seq_gaps, 0u);
  ASSERT_GE(got.currents.size(), 100u);
  EXPECT_LE(got.currents.size(), 101u);
  for (std::size_t i = 0; i < got.currents.size(); ++i) {
    EXPECT_EQ(got.currents[i].seq, i);
    for (int c = 0; c < kChannels; ++c) ASSERT_EQ(got.currents[i].counts[c], expected_count(c));
  }
  // The 1 kHz tick drives the frames: every period is 10 ms, to within a main-loop pass.
  const std::vector<uint64_t> t = current_frame_times(log);
  ASSERT_GE(t.size(), 100u);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt_ms = static_cast<double>(t[i] - t[i - 1]) * 1e-6;
    EXPECT_NEAR(dt_ms, 10.0, 0.1) << "frame " << i;
  }
  EXPECT_TRUE(got.imu.empty());
}

// A step on the inputs reaches the host in the first frame whose sweep began after it: the
// sweep for a frame starts 7 ticks before the frame is due, so that frame leaves the board
// 7..17 ms after the step (free-running sweeps could take a sweep plus a frame period more:
// up to 21 ms). Ten steps at phases spread over a frame period.
TEST(AvrBoard, a_step_reaches_the_first_frame_whose_sweep_began_after_it) {
  AvrBoard b(config(/*imu_present=*/false));
  set_inputs(b);
  b.run_for(20 * kMs);
  b.send({'F'});
  b.run_for(50 * kMs);
  const uint16_t lo = 204, hi = 409;  // 1.0 V, 2.0 V
  double worst_ms = 0;
  for (int k = 0; k < 10; ++k) {
    for (int c : {0, 10}) b.set_input_V(c, centre_V(lo));
    b.run_for(40 * kMs + 1'030'000);  // settle, and move the phase on by 1.03 ms
    const uint64_t t_step = b.sim_ns();
    for (int c : {0, 10}) b.set_input_V(c, centre_V(hi));
    b.run_for(40 * kMs);
    hw::FramedParser parser(kChannels);
    Collected got;
    std::vector<uint64_t> t_frame;
    const std::vector<TxByte> log = b.tx_log();
    for (std::size_t i = 0; i < log.size(); ++i) {
      if (log[i].t_ns < t_step) continue;
      const std::size_t before = got.currents.size();
      parser.push(log[i].byte, got);
      if (got.currents.size() > before) t_frame.push_back(log[i].t_ns);
    }
    ASSERT_GE(got.currents.size(), 3u);
    std::size_t first_full = got.currents.size();
    for (std::size_t i = 0; i < got.currents.size(); ++i) {
      const CurrentCounts& f = got.currents[i];
      EXPECT_TRUE(f.counts[0] == lo || f.counts[0] >= hi - 1) << "step " << k;  // no mixing
      if (f.counts[0] == hi && f.counts[10] == hi) {
        first_full = i;
        break;
      }
    }
    ASSERT_LT(first_full, got.currents.size()) << "step " << k;
    // The frame's start: its last byte's time less its 30 bytes on the line (2.6 ms).
    const double after_ms = static_cast<double>(t_frame[first_full] - t_step) * 1e-6 - 2.55;
    worst_ms = std::max(worst_ms, after_ms);
    EXPECT_LT(after_ms, 17.2) << "step " << k;
  }
  EXPECT_GT(worst_ms, 12.0);  // the phases did span a frame period
}

TEST(AvrBoard, imu_frames_carry_the_chips_data_after_configuring_them) {
  AvrBoard b(config(/*imu_present=*/true));
  set_inputs(b);
  const std::array<int16_t, 6> raw = {123, -456, 7890, -12, 34, 256};
  b.set_imu_raw(raw);
  b.run_for(20 * kMs);
  b.send({'F'});
  b.run_for(205 * kMs);
  const ImuRegisters regs = b.imu_registers();
  EXPECT_EQ(regs.itg[imu::kItgPwrMgm], imu::kItgClkPllX);
  EXPECT_EQ(regs.itg[imu::kItgSmplrtDiv], imu::kItgDiv200Hz);
  EXPECT_EQ(regs.itg[imu::kItgDlpfFs], imu::kItgDlpfFs2000Hz42);
  EXPECT_EQ(regs.adxl[imu::kAdxlBwRate], imu::kAdxlRate200Hz);
  EXPECT_EQ(regs.adxl[imu::kAdxlDataFormat], imu::kAdxlFullRes16g);
  EXPECT_EQ(regs.adxl[imu::kAdxlPowerCtl], imu::kAdxlMeasure);
  hw::FramedParser parser(kChannels);
  Collected got;
  for (const TxByte& t : b.tx_log()) parser.push(t.byte, got);
  EXPECT_EQ(parser.stats().crc_errors + parser.stats().seq_gaps, 0u);
  ASSERT_GE(got.imu.size(), 19u);
  // One IMU frame after each current frame (the run may end between the two).
  EXPECT_GE(got.imu.size() + 1, got.currents.size());
  EXPECT_LE(got.imu.size(), got.currents.size());
  const hw::RawImuFrame& last = got.imu.back();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(last.gyro_raw[i], raw[i]);
    EXPECT_EQ(last.accel_raw[i], raw[3 + i]);
  }
  const AvrBoardStats s = b.stats();
  EXPECT_EQ(s.twi_nacks, 0u);
  EXPECT_GE(s.imu_data_reads, 2 * 35u);  // both chips at 200 Hz for ~0.2 s
}

TEST(AvrBoard, no_imu_frames_and_nacked_addresses_without_the_chips_then_found_once_fitted) {
  AvrBoard b(config(/*imu_present=*/false));
  set_inputs(b);
  b.run_for(20 * kMs);
  b.send({'F'});
  b.run_for(500 * kMs);
  AvrBoardStats s = b.stats();
  EXPECT_GE(s.twi_nacks, 1u);  // the boot-time probe
  EXPECT_EQ(s.imu_data_reads, 0u);
  {
    hw::FramedParser parser(kChannels);
    Collected got;
    for (const TxByte& t : b.tx_log()) parser.push(t.byte, got);
    EXPECT_GE(got.currents.size(), 49u);
    EXPECT_TRUE(got.imu.empty());
  }
  // Plugged in late: the once-a-second probe finds the chips and IMU frames start.
  b.set_imu_present(true);
  const uint64_t t_plug = b.sim_ns();
  b.run_for(1100 * kMs);
  s = b.stats();
  EXPECT_GT(s.imu_data_reads, 0u);
  hw::FramedParser parser(kChannels);
  Collected got;
  for (uint8_t byte : bytes_since(b.tx_log(), t_plug)) parser.push(byte, got);
  EXPECT_FALSE(got.imu.empty());
}

TEST(AvrBoard, watchdog_resets_the_board_when_the_main_loop_stalls) {
  AvrBoard b(config(/*imu_present=*/false));
  set_inputs(b);
  b.run_for(20 * kMs);
  b.send({'F'});
  b.run_for(100 * kMs);
  ASSERT_EQ(b.stats().resets, 0u);
  const uint64_t t_stall = b.sim_ns();
  b.stall_main_loop();
  b.run_for(400 * kMs);
  const AvrBoardStats s = b.stats();
  ASSERT_EQ(s.resets, 1u);
  const double reset_after_ms = static_cast<double>(s.last_reset_ns - t_stall) * 1e-6;
  EXPECT_GT(reset_after_ms, 200.0);  // WDTO_250MS, from the last kick before the stall
  EXPECT_LT(reset_after_ms, 300.0);
  // Nothing was sent while stalled, and the board came back in legacy mode (not streaming).
  const std::vector<TxByte> log = b.tx_log();
  for (const TxByte& t : log) {
    EXPECT_FALSE(t.t_ns > t_stall + kMs && t.t_ns < s.last_reset_ns) << "sent while stalled";
    if (t.t_ns > t_stall + kMs && t.t_ns < s.last_reset_ns) break;
  }
  EXPECT_TRUE(bytes_since(log, s.last_reset_ns).empty());
  const uint64_t t_ask = b.sim_ns();
  b.send({'?'});
  b.run_for(10 * kMs);
  EXPECT_EQ(bytes_since(b.tx_log(), t_ask).size(), 46u);  // alive again, answering polls
}

TEST(AvrBoard, garbage_on_the_line_does_not_wedge_it) {
  AvrBoard b(config(/*imu_present=*/false));
  set_inputs(b);
  b.run_for(20 * kMs);
  b.send({'F'});
  b.run_for(30 * kMs);
  // 2000 bytes of noise at the full line rate (0.17 s), none of them a command byte.
  std::vector<uint8_t> noise;
  uint32_t x = 12345;
  while (noise.size() < 2000) {
    x = x * 1103515245u + 12345u;
    const auto v = static_cast<uint8_t>(x >> 16);
    if (v != '?' && v != 'F' && v != 'S') noise.push_back(v);
  }
  const uint64_t t0 = b.sim_ns();
  b.send(noise);
  b.run_for(400 * kMs);
  EXPECT_GE(b.stats().rx_bytes, 2001u);
  hw::FramedParser parser(kChannels);
  Collected got;
  for (uint8_t byte : bytes_since(b.tx_log(), t0)) parser.push(byte, got);
  EXPECT_EQ(parser.stats().crc_errors + parser.stats().seq_gaps, 0u);
  EXPECT_GE(got.currents.size(), 39u);  // still 100 Hz through the noise
  EXPECT_EQ(b.stats().resets, 0u);
  b.send({'S'});
  b.run_for(20 * kMs);
  const uint64_t t_ask = b.sim_ns();
  b.send({'?'});
  b.run_for(10 * kMs);
  EXPECT_EQ(bytes_since(b.tx_log(), t_ask).size(), 46u);
}

}  // namespace
}  // namespace poise::avr
