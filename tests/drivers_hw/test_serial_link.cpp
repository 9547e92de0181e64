// The termios layer: baud rates, raw bytes both ways over a pty, and a missing device.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <vector>

#include "drivers/serial/serial_link.hpp"
#include "drivers/serial/serial_port.hpp"
#include "tests/drivers_hw/wait_until.hpp"
#include "tools/emu/pty_pair.hpp"

namespace poise::hw {
namespace {

namespace dev = poise::emu;

TEST(SerialPort, knows_the_baud_rates_of_the_hardware) {
  for (int b : {9600, 19200, 38400, 57600, 115200, 230400, 1000000, 2000000, 3000000, 4000000}) {
    EXPECT_TRUE(baud_to_speed(b).has_value()) << b;
  }
  EXPECT_FALSE(baud_to_speed(12345).has_value());
  EXPECT_FALSE(baud_to_speed(0).has_value());
}

TEST(SerialPort, passes_all_byte_values_raw_both_ways) {
  dev::PtyPair pty;
  SerialPort port;
  ASSERT_TRUE(port.open(pty.slave_path(), 115200));
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<uint8_t>(i);
  ASSERT_EQ(::write(pty.master(), all.data(), all.size()), 256);
  std::vector<uint8_t> got;
  ASSERT_TRUE(test::wait_until([&] {
    uint8_t buf[300];
    std::size_t n = 0;
    if (port.read_some(buf, sizeof buf, n) == SerialPort::Io::kOk)
      got.insert(got.end(), buf, buf + n);
    return got.size() >= 256;
  }));
  EXPECT_EQ(got, all);  // no CR/LF translation, no XON/XOFF, no echo
  ASSERT_EQ(port.write_all(all.data(), all.size(), 100), SerialPort::Io::kOk);
  std::vector<uint8_t> back(256);
  std::size_t total = 0;
  ASSERT_TRUE(test::wait_until([&] {
    const ssize_t r = ::read(pty.master(), back.data() + total, back.size() - total);
    if (r > 0) total += static_cast<std::size_t>(r);
    return total == 256;
  }));
  EXPECT_EQ(back, all);
}

TEST(SerialPort, empty_line_reads_as_would_block_and_closed_master_as_hangup) {
  dev::PtyPair pty;
  SerialPort port;
  ASSERT_TRUE(port.open(pty.slave_path(), 57600));
  uint8_t buf[8];
  std::size_t n = 0;
  EXPECT_EQ(port.read_some(buf, sizeof buf, n), SerialPort::Io::kWouldBlock);
  EXPECT_EQ(port.wait_readable(1), SerialPort::Io::kWouldBlock);
  pty.close_master();
  // poll reports the hang-up as readable (POLLIN|POLLHUP); the read then says kHangup.
  EXPECT_NE(port.wait_readable(100), SerialPort::Io::kWouldBlock);
  EXPECT_EQ(port.read_some(buf, sizeof buf, n), SerialPort::Io::kHangup);
}

TEST(SerialPort, missing_device_and_bad_baud_fail_to_open) {
  SerialPort port;
  EXPECT_FALSE(port.open("/nonexistent/tty", 115200));
  EXPECT_NE(port.error(), 0);
  dev::PtyPair pty;
  EXPECT_FALSE(port.open(pty.slave_path(), 12345));
}

class NullDevice final : public SerialDevice {
 public:
  void on_bytes(const uint8_t*, std::size_t, int64_t) override {}
  int64_t on_tick(SerialLink&, int64_t now_ns) override { return now_ns + 5'000'000; }
};

TEST(SerialLink, absent_device_is_retried_and_counted_without_blocking_stop) {
  NullDevice dev;
  SerialLinkConfig cfg;
  cfg.path = "/nonexistent/tty";
  cfg.reopen_interval_ms = 5;
  SerialLink link(cfg, dev);
  link.start();
  ASSERT_TRUE(test::wait_until([&] { return link.stats().open_failures >= 3; }));
  link.stop();
  EXPECT_EQ(link.stats().opens, 0u);
}

}  // namespace
}  // namespace poise::hw
