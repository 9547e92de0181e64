// SSC-32: calibration, command text, line budget, reply parsing, and the driver over a pty.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "drivers/io/servo_pulse.hpp"
#include "drivers/ssc32/ssc32.hpp"
#include "drivers/ssc32/ssc32_calibration.hpp"
#include "drivers/ssc32/ssc32_command.hpp"
#include "drivers/ssc32/ssc32_reply_parser.hpp"
#include "tests/drivers_hw/wait_until.hpp"
#include "tools/emu/pty_pair.hpp"
#include "tools/emu/ssc32_emu.hpp"

namespace poise::hw {
namespace {

namespace dev = poise::emu;

using std::numbers::pi;

TEST(ServoPulse, applies_neutral_sign_scale_and_offset) {
  ServoPulseMap m;
  m.neutral_us = 1450;
  m.sign = -1;
  m.us_per_rad = 600;
  EXPECT_EQ(servo_pulse_us(m, 0.0, 0).us, 1450);
  EXPECT_EQ(servo_pulse_us(m, 0.5, 0).us, 1150);
  EXPECT_EQ(servo_pulse_us(m, -0.5, 0).us, 1750);
  EXPECT_FALSE(servo_pulse_us(m, 0.5, 0).clamped);
  m.offset_rad = 0.5;  // the servo's neutral is at q = 0.5
  EXPECT_EQ(servo_pulse_us(m, 0.5, 0).us, 1450);
  EXPECT_NEAR(servo_angle_rad(m, 1150), 1.0, 1e-12);
}

TEST(ServoPulse, clamps_only_to_the_pulse_range_and_a_nan_holds_the_last_pulse) {
  ServoPulseMap m;
  m.us_per_rad = 1000;
  EXPECT_EQ(servo_pulse_us(m, 0.9, 0).us, 2400);  // no joint limits here: the limiter's job
  EXPECT_FALSE(servo_pulse_us(m, 0.9, 0).clamped);
  EXPECT_EQ(servo_pulse_us(m, 5.0, 0).us, 2500);
  EXPECT_EQ(servo_pulse_us(m, -5.0, 0).us, 500);
  EXPECT_TRUE(servo_pulse_us(m, -5.0, 0).clamped);
  const ServoPulse nan = servo_pulse_us(m, std::nan(""), 1723);
  EXPECT_EQ(nan.us, 1723);
  EXPECT_TRUE(nan.held);
  EXPECT_FALSE(nan.clamped);
  EXPECT_EQ(servo_pulse_us(m, INFINITY, 1600).us, 1600);
}

TEST(Ssc32Command, formats_group_move_with_time) {
  const int ch[3] = {0, 12, 31};
  const int pw[3] = {1500, 600, 2500};
  char out[64];
  const std::size_t n = format_group_move(out, sizeof out, ch, pw, 3, 20);
  EXPECT_EQ(std::string(out, n), "#0P1500#12P600#31P2500T20\r");
  EXPECT_EQ(format_group_move(out, 10, ch, pw, 3, 20), 0u);  // does not fit: nothing
}

TEST(Ssc32Command, formats_pulse_query) {
  const int ch[2] = {3, 17};
  char out[32];
  const std::size_t n = format_query_pulse(out, sizeof out, ch, 2);
  EXPECT_EQ(std::string(out, n), "QP 3 QP 17 \r");
}

TEST(Ssc32Command, thirteen_channels_at_115200_fit_about_100_moves_per_second) {
  int ch[13];
  for (int i = 0; i < 13; ++i) ch[i] = i;
  EXPECT_EQ(group_move_bytes(ch, 13, 20), 98u);
  EXPECT_NEAR(max_move_rate_hz(115200, 98), 117.55, 0.01);
  for (int i = 0; i < 13; ++i) ch[i] = 16 + i;  // all two-digit: the worst case
  EXPECT_EQ(group_move_bytes(ch, 13, 20), 108u);
  EXPECT_NEAR(max_move_rate_hz(115200, 108), 106.67, 0.01);
  // 50 Hz, the SSC-32's own pulse rate, uses under half the line.
  EXPECT_LT(50.0 / max_move_rate_hz(115200, 108), 0.5);
}

TEST(Ssc32ReplyParser, decodes_one_byte_per_channel_and_counts_errors) {
  Ssc32ReplyParser p;
  EXPECT_FALSE(p.push(150));  // nothing asked
  EXPECT_EQ(p.stats().unexpected_bytes, 1u);
  p.expect(2);
  EXPECT_FALSE(p.push(150));
  EXPECT_TRUE(p.push(60));
  EXPECT_EQ(p.pulse_us()[0], 1500);
  EXPECT_EQ(p.pulse_us()[1], 600);
  p.expect(2);
  p.push(10);  // 100 µs: impossible
  EXPECT_FALSE(p.push(150));
  EXPECT_EQ(p.stats().out_of_range, 1u);
  p.expect(3);
  p.push(150);
  p.timeout();
  EXPECT_EQ(p.stats().truncated, 1u);
  EXPECT_EQ(p.stats().replies_ok, 1u);
}

Ssc32Config two_channels() {
  Ssc32Config cfg;
  Ssc32Channel a;
  a.joint = 0;
  a.channel = 4;
  Ssc32Channel b;
  b.joint = 2;
  b.channel = 17;
  b.map.sign = -1;
  b.map.neutral_us = 1400;
  cfg.channels = {a, b};
  cfg.rate_hz = 100;
  cfg.query_every = 3;
  cfg.reply_timeout_ms = 1000;  // generous: these tests must not depend on scheduling
  return cfg;
}

// The driver under test and an emulated SSC-32 on the two ends of a pseudo-terminal, the link
// started (a silent emulator is made silent first).
struct Ssc32OnPty {
  explicit Ssc32OnPty(const Ssc32Config& cfg, bool silent = false)
      : emu(pty.master()), servo(cfg), link(link_to(pty.slave_path()), servo) {
    emu.set_silent(silent);
    link.start();
  }
  static SerialLinkConfig link_to(const std::string& path) {
    SerialLinkConfig lc;
    lc.path = path;
    return lc;
  }
  dev::PtyPair pty;
  dev::Ssc32Emu emu;
  Ssc32 servo;
  SerialLink link;
};

TEST(Ssc32Pty, sends_calibrated_group_moves_and_queries_them_back) {
  Ssc32OnPty s(two_channels());
  JointCommand cmd;
  cmd.n_joints = 3;
  cmd.q_rad[0] = 0.25 * pi;  // +500 µs at the default 2000 µs per 180°
  cmd.q_rad[2] = 0.1 * pi;   // reversed: 1400 - 200
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] { return s.emu.pulse(4) == 2000 && s.emu.pulse(17) == 1200; }));
  EXPECT_EQ(s.emu.last_time_ms(), 10);  // T = one command period at 100 Hz
  ASSERT_TRUE(test::wait_until([&] { return s.servo.stats().replies_ok >= 2; }));
  EXPECT_EQ(s.emu.malformed(), 0u);
  EXPECT_EQ(s.servo.stats().reply_timeouts, 0u);
  EXPECT_EQ(s.servo.stats().clamped, 0u);
  EXPECT_EQ(s.servo.stats().readback_mismatches, 0u);  // it answers what it was sent
}

TEST(Ssc32Pty, read_back_other_than_sent_is_a_mismatch) {
  Ssc32OnPty s(two_channels());
  s.emu.set_readback_offset_us(100);  // 5x the tolerance
  JointCommand cmd;
  cmd.n_joints = 3;
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] { return s.servo.stats().replies_ok >= 2; }));
  EXPECT_GE(s.servo.stats().readback_mismatches, 1u);
  // Within the tolerance (QP's 10 µs steps) it is not.
  s.emu.set_readback_offset_us(kSsc32ReadbackToleranceUs - 10);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a reply in flight
  const uint64_t before = s.servo.stats().readback_mismatches;
  const uint64_t ok = s.servo.stats().replies_ok;
  ASSERT_TRUE(test::wait_until([&] { return s.servo.stats().replies_ok >= ok + 3; }));
  EXPECT_EQ(s.servo.stats().readback_mismatches, before);
}

TEST(Ssc32Pty, out_of_range_command_is_clamped_and_counted) {
  Ssc32OnPty s(two_channels());
  JointCommand cmd;
  cmd.n_joints = 3;
  cmd.q_rad[0] = 10.0;  // far beyond the +90° limit
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] { return s.emu.pulse(4) == 2500; }));
  // The driver publishes its counters after the write, which the emulator may read first.
  EXPECT_TRUE(test::wait_until([&] { return s.servo.stats().clamped > 0; }));
  EXPECT_EQ(s.emu.malformed(), 0u);
}

TEST(Ssc32Pty, nan_holds_the_last_pulse_and_is_counted) {
  Ssc32OnPty s(two_channels());
  JointCommand cmd;
  cmd.n_joints = 3;
  cmd.q_rad[0] = std::nan("");  // before any finite command: nothing to hold, nothing sent
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] { return s.servo.stats().held > 0 && s.emu.moves() > 0; }));
  EXPECT_EQ(s.emu.target(4), 0);
  EXPECT_EQ(s.emu.target(17), 1400);
  cmd.q_rad[0] = 0.25 * pi;
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] { return s.emu.target(4) == 2000; }));
  cmd.q_rad[0] = std::nan("");
  const uint64_t held = s.servo.stats().held, moves = s.emu.moves();
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until(
      [&] { return s.servo.stats().held > held + 1 && s.emu.moves() > moves + 1; }));
  EXPECT_EQ(s.emu.target(4), 2000);  // held, not the neutral 1500
  EXPECT_EQ(s.emu.malformed(), 0u);
  EXPECT_EQ(s.servo.stats().clamped, 0u);
}

TEST(Ssc32Pty, no_command_means_no_move_and_silent_controller_times_out) {
  Ssc32Config cfg = two_channels();
  cfg.reply_timeout_ms = 20;
  Ssc32OnPty s(cfg, /*silent=*/true);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(s.emu.moves(), 0u);  // nothing moves before the pipeline has said where to
  JointCommand cmd;
  cmd.n_joints = 3;
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] { return s.servo.stats().reply_timeouts >= 2; }));
  EXPECT_GT(s.emu.moves(), 0u);
}

TEST(Ssc32Pty, missing_joint_in_command_is_skipped_and_counted) {
  Ssc32OnPty s(two_channels());
  JointCommand cmd;
  cmd.n_joints = 1;  // joint 2 absent
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] { return s.emu.pulse(4) == 1500; }));
  EXPECT_EQ(s.emu.pulse(17), 0);
  EXPECT_GT(s.servo.stats().missing_joint, 0u);
}

}  // namespace
}  // namespace poise::hw

namespace poise::hw {
namespace {

TEST(Ssc32Pty, held_servos_are_set_once_after_open) {
  Ssc32Config cfg = two_channels();
  cfg.held = {{24, 1600}, {9, 1400}};
  Ssc32OnPty s(cfg);
  JointCommand cmd;
  cmd.n_joints = 3;
  s.servo.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] { return s.emu.moves() >= 3; }));
  EXPECT_EQ(s.emu.pulse(24), 1600);
  EXPECT_EQ(s.emu.pulse(9), 1400);
  EXPECT_EQ(s.emu.last_command().find("#24P"), std::string::npos);  // not resent every move
}

}  // namespace
}  // namespace poise::hw
