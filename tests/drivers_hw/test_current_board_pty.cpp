// The current board driver over a real pseudo-terminal, against the emulated board that
// runs the firmware's protocol code; every bad-input case the issue lists.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "drivers/current_board/current_board.hpp"
#include "drivers/firmware/frame_format.hpp"
#include "drivers/serial/monotonic_clock.hpp"
#include "drivers/serial/serial_link.hpp"
#include "tests/drivers_hw/wait_until.hpp"
#include "tools/emu/board_emu.hpp"
#include "tools/emu/pty_pair.hpp"

namespace poise::hw {
namespace {

namespace dev = poise::emu;

using dev::BoardEmu;
using dev::PtyPair;
using test::wait_until;

std::vector<uint8_t> frame(uint16_t seq, const std::vector<uint16_t>& v) {
  std::vector<uint8_t> out(520);  // GCC cannot see that n <= 16 here
  out.resize(fw::encode_frame(out.data(), fw::kTypeCurrents, seq, v.data(),
                              static_cast<uint8_t>(v.size())));
  return out;
}

SerialLinkConfig link_config(const std::string& path) {
  SerialLinkConfig c;
  c.path = path;
  c.baud = 115200;
  c.reopen_interval_ms = 20;
  return c;
}

// Reads the mailbox until a sample with the given first count arrives.
bool wait_for_count(CurrentBoard& board, uint16_t first, CurrentCounts& got) {
  return wait_until([&] {
    board.currents().read(got);
    return board.currents().has_value() && got.counts[0] == first && got.flags == 0;
  });
}

TEST(CurrentBoardPty, legacy_polls_and_time_stamps_each_reply) {
  PtyPair pty;
  BoardEmu emu(pty.master(), 11, 10);
  emu.set_counts({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 1023});
  CurrentBoardConfig cfg;
  cfg.protocol = BoardProtocolKind::kLegacy;
  cfg.n_channels = 11;
  CurrentBoard board(cfg);
  SerialLink link(link_config(pty.slave_path()), board);
  const int64_t t_start = monotonic_ns();
  link.start();
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board, 0, got));
  EXPECT_EQ(got.n_channels, 11);
  EXPECT_EQ(got.counts[10], 1023);
  EXPECT_EQ(got.counts[4], 4);
  EXPECT_GE(got.t_rx_ns, t_start);
  EXPECT_LE(got.t_rx_ns, monotonic_ns());
  ASSERT_TRUE(wait_until([&] { return board.stats().samples >= 5; }));
  link.stop();
  EXPECT_GE(emu.polls_seen(), 5u);
  EXPECT_EQ(board.stats().bad_digit + board.stats().crc_errors, 0u);
}

TEST(CurrentBoardPty, framed_streams_counts_and_serial_imu) {
  PtyPair pty;
  BoardEmu emu(pty.master(), 11, 5, /*with_imu=*/true);
  emu.set_counts({321});
  emu.set_imu_raw({1438, 0, -1438, 0, 0, 256});  // ~100 deg/s about x, ~1 g on z
  CurrentBoardConfig cfg;
  cfg.protocol = BoardProtocolKind::kFramed;
  CurrentBoard board(cfg);
  SerialLink link(link_config(pty.slave_path()), board);
  link.start();
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board, 321, got));
  ImuReading imu;
  ASSERT_TRUE(wait_until([&] {
    board.imu().read(imu);
    return board.imu().has_value();
  }));
  EXPECT_NEAR(imu.gyro_radps[0], 1438 / 14.375 * std::numbers::pi / 180, 1e-9);
  EXPECT_NEAR(imu.gyro_radps[2], -1438 / 14.375 * std::numbers::pi / 180, 1e-9);
  EXPECT_NEAR(imu.accel_mps2[2], 256 * 0.0039 * 9.80665, 1e-9);
  EXPECT_EQ(imu.flags, 0u);
  ASSERT_TRUE(wait_until([&] { return board.stats().samples >= 10; }));
  const CurrentBoardStats s = board.stats();
  EXPECT_EQ(s.crc_errors, 0u);
  EXPECT_EQ(s.seq_gaps, 0u);
  EXPECT_GE(s.imu_samples, 1u);
}

// A silent emulated board, into which a test injects exact byte sequences, and the driver with
// the given configuration, connected to it over a pseudo-terminal.
class Injection : public ::testing::Test {
 protected:
  explicit Injection(const CurrentBoardConfig& config)
      : emu_(pty_.master(), 2, 10), board_(config), link_(link_config(pty_.slave_path()), board_) {
    emu_.set_silent(true);
    link_.start();
    EXPECT_TRUE(wait_until([&] { return link_.connected(); }));
  }
  void send(const std::string& s) { emu_.send_raw(std::vector<uint8_t>(s.begin(), s.end())); }
  PtyPair pty_;
  BoardEmu emu_;
  CurrentBoard board_;
  SerialLink link_;
};

// The remaining framed cases.
class FramedInjection : public Injection {
 protected:
  FramedInjection() : Injection(config()) {}
  static CurrentBoardConfig config() {
    CurrentBoardConfig c;
    c.protocol = BoardProtocolKind::kFramed;
    c.n_channels = 2;
    c.silence_timeout_ms = 60;
    return c;
  }
};

TEST_F(FramedInjection, garbage_bytes_are_counted_and_frames_still_arrive) {
  emu_.send_raw({0x13, 0x37, 0xA5, 0x00, 0xFF});
  emu_.send_raw(frame(1, {11, 12}));
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board_, 11, got));
  EXPECT_EQ(got.counts[1], 12);
  EXPECT_EQ(board_.stats().garbage_bytes, 5u);
}

TEST_F(FramedInjection, crc_error_flags_last_good_sample_corrupt_until_next_good_frame) {
  emu_.send_raw(frame(1, {11, 12}));
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board_, 11, got));
  auto bad = frame(2, {99, 12});
  bad[8] ^= 0x40;
  emu_.send_raw(bad);
  ASSERT_TRUE(wait_until([&] { return board_.stats().crc_errors == 1; }));
  ASSERT_TRUE(wait_until([&] {
    board_.currents().read(got);
    return (got.flags & kSampleCorrupt) != 0;
  }));
  EXPECT_EQ(got.counts[0], 11);  // the last good value, not the corrupted one
  emu_.send_raw(frame(3, {13, 14}));
  ASSERT_TRUE(wait_for_count(board_, 13, got));
  EXPECT_EQ(board_.stats().seq_gaps, 1u);  // frame 2 never arrived intact
}

TEST_F(FramedInjection, truncated_frame_is_dropped_after_silence) {
  auto f = frame(1, {11, 12});
  f.resize(f.size() - 3);
  emu_.send_raw(f);
  ASSERT_TRUE(wait_until([&] { return board_.stats().truncated >= 1; }));
  EXPECT_GE(board_.stats().timeouts, 1u);
  emu_.send_raw(frame(2, {21, 22}));
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board_, 21, got));
}

TEST_F(FramedInjection, overlong_frame_header_is_rejected) {
  emu_.send_raw({0xA5, 0x5A, 0x01, 0x00, 0x00, 200});
  emu_.send_raw(frame(1, {31, 32}));
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board_, 31, got));
  EXPECT_EQ(board_.stats().bad_header, 1u);
}

TEST_F(FramedInjection, count_above_1023_is_out_of_range) {
  emu_.send_raw(frame(1, {11, 12}));
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board_, 11, got));
  emu_.send_raw(frame(2, {4000, 12}));
  ASSERT_TRUE(wait_until([&] { return board_.stats().out_of_range == 1; }));
  ASSERT_TRUE(wait_until([&] {
    board_.currents().read(got);
    return (got.flags & kSampleOutOfRange) != 0;
  }));
  EXPECT_EQ(got.counts[0], 11);
}

TEST_F(FramedInjection, silent_board_is_asked_to_start_again_and_counts_timeouts) {
  ASSERT_TRUE(wait_until([&] { return board_.stats().timeouts >= 2; }));
  // 'F' on open, then again after each silence timeout. The emulator's thread reads the bytes
  // on its own schedule: wait for it rather than race it.
  EXPECT_TRUE(wait_until([&] { return emu_.host_bytes() >= 3u; }));
  CurrentCounts got;
  EXPECT_FALSE(board_.currents().read(got));
  EXPECT_FALSE(board_.currents().has_value());
}

class LegacyInjection : public Injection {
 protected:
  LegacyInjection() : Injection(config()) {}
  static CurrentBoardConfig config() {
    CurrentBoardConfig c;
    c.protocol = BoardProtocolKind::kLegacy;
    c.n_channels = 2;
    c.poll_hz = 200;
    c.response_timeout_ms = 2000;  // long: replies are injected by the test, not timed out
    return c;
  }
};

TEST_F(LegacyInjection, wrong_digits_truncated_overlong_and_out_of_range_are_counted) {
  send("10051006\r\n");
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board_, 5, got));
  send("10x51006\r\n10051\r\n100510061007\r\n09991006\r\n");
  ASSERT_TRUE(wait_until([&] {
    const auto s = board_.stats();
    return s.bad_digit == 1 && s.truncated == 1 && s.overlong == 1 && s.out_of_range == 1;
  }));
  ASSERT_TRUE(wait_until([&] {
    board_.currents().read(got);
    return (got.flags & kSampleOutOfRange) != 0;
  }));
  EXPECT_EQ(got.counts[0], 5);
  send("10071008\r\n");
  ASSERT_TRUE(wait_for_count(board_, 7, got));
  EXPECT_EQ(board_.stats().samples, 2u);
}

TEST(CurrentBoardPty, legacy_silent_board_times_out_every_poll) {
  PtyPair pty;
  BoardEmu emu(pty.master(), 2, 10);
  emu.set_silent(true);
  CurrentBoardConfig cfg;
  cfg.protocol = BoardProtocolKind::kLegacy;
  cfg.n_channels = 2;
  cfg.response_timeout_ms = 5;
  CurrentBoard board(cfg);
  SerialLink link(link_config(pty.slave_path()), board);
  link.start();
  ASSERT_TRUE(wait_until([&] { return board.stats().timeouts >= 3; }));
  EXPECT_GE(board.stats().polls, 3u);
  EXPECT_EQ(board.stats().samples, 0u);
}

TEST(CurrentBoardPty, unplug_is_counted_and_replug_behind_same_path_resumes) {
  auto pty = std::make_unique<PtyPair>();
  auto emu = std::make_unique<BoardEmu>(pty->master(), 2, 5);
  emu->set_counts({40, 41});
  dev::DeviceLink dev(pty->slave_path());
  CurrentBoardConfig cfg;
  cfg.protocol = BoardProtocolKind::kFramed;
  cfg.n_channels = 2;
  CurrentBoard board(cfg);
  SerialLink link(link_config(dev.path()), board);
  link.start();
  CurrentCounts got;
  ASSERT_TRUE(wait_for_count(board, 40, got));
  emu->stop();
  pty->close_master();  // unplug
  ASSERT_TRUE(wait_until([&] { return link.stats().disconnects == 1; }));
  ASSERT_TRUE(wait_until([&] { return link.stats().open_failures >= 2; }));
  EXPECT_FALSE(link.connected());
  // Replug: a new device appears behind the same path.
  auto pty2 = std::make_unique<PtyPair>();
  BoardEmu emu2(pty2->master(), 2, 5);
  emu2.set_counts({50, 51});
  dev.repoint(pty2->slave_path());
  ASSERT_TRUE(wait_for_count(board, 50, got));
  EXPECT_EQ(link.stats().opens, 2u);
  link.stop();
}

// Nobody reads the line (the host has gone; the pair holds the slave open): a megabyte sent
// overflows the pty's buffer many times over. The emulator drops what does not fit, as a
// UART would, instead of blocking with its lock held, and goes on streaming frames and taking
// new counts.
TEST(CurrentBoardPty, emulator_never_blocks_on_a_line_nobody_reads) {
  PtyPair pty;
  BoardEmu emu(pty.master(), 2, 1);
  {  // a host that starts the stream and leaves
    const int fd = ::open(pty.slave_path().c_str(), O_RDWR | O_NOCTTY);
    ASSERT_GE(fd, 0);
    const uint8_t start = fw::kCmdStartFramed;
    ASSERT_EQ(::write(fd, &start, 1), 1);
    ::close(fd);
  }
  ASSERT_TRUE(wait_until([&] { return emu.frames_sent() > 0; }));
  std::atomic<bool> sent{false};
  std::thread sender([&] {
    emu.send_raw(std::vector<uint8_t>(1 << 20, 0x55));
    sent.store(true);
  });
  const bool returned = wait_until([&] { return sent.load(); }, std::chrono::seconds(10));
  if (!returned) {  // drain the line, so that the blocked write ends and the test with it
    const int fd = ::open(pty.slave_path().c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
    uint8_t buf[4096];
    while (!sent.load()) {
      if (::read(fd, buf, sizeof buf) <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ::close(fd);
  }
  sender.join();
  ASSERT_TRUE(returned) << "send_raw blocked on a full line";
  emu.set_counts({1, 2});  // takes the lock the streaming thread shares
  const uint64_t frames = emu.frames_sent();
  EXPECT_TRUE(wait_until([&] { return emu.frames_sent() >= frames + 5; }));
}

}  // namespace
}  // namespace poise::hw
