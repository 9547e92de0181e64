// Dynamixel Protocol 2.0: ROBOTIS's documented example packets, stuffing, the parser's
// error paths, and the bus driver over a pty against an emulated servo chain.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "drivers/dynamixel/dxl_bus.hpp"
#include "drivers/dynamixel/dxl_protocol.hpp"
#include "tests/drivers_hw/wait_until.hpp"
#include "tools/emu/dxl_emu.hpp"
#include "tools/emu/pty_pair.hpp"

namespace poise::hw {
namespace {

namespace dev = poise::emu;

using Bytes = std::vector<uint8_t>;
using std::numbers::pi;

Bytes build(uint8_t id, uint8_t inst, const Bytes& params) {
  Bytes out(600);
  out.resize(dxl::build_packet(out.data(), out.size(), id, inst, params.data(), params.size()));
  return out;
}

std::vector<dxl::Packet> parse_all(dxl::PacketParser& p, const Bytes& bytes) {
  std::vector<dxl::Packet> out;
  for (uint8_t b : bytes) {
    if (p.push(b)) out.push_back(p.packet());
  }
  return out;
}

// The examples below are the ones printed in ROBOTIS's Protocol 2.0 e-manual
// (emanual.robotis.com/docs/en/dxl/protocol2/), for an XM430-W350 with ID 1 (and ID 2).
TEST(DxlProtocol, builds_robotis_ping_example) {
  EXPECT_EQ(build(1, dxl::kInstPing, {}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
}

TEST(DxlProtocol, builds_robotis_read_and_write_examples) {
  EXPECT_EQ(
      build(1, dxl::kInstRead, {0x84, 0x00, 0x04, 0x00}),
      (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15}));
  EXPECT_EQ(build(1, dxl::kInstWrite, {0x74, 0x00, 0x00, 0x02, 0x00, 0x00}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00,
                   0x00, 0xCA, 0x89}));
}

TEST(DxlProtocol, builds_robotis_sync_read_example) {
  const uint8_t ids[2] = {1, 2};
  Bytes out(64);
  out.resize(dxl::build_sync_read(out.data(), out.size(), dxl::kAddrPresentPosition, 4, ids, 2));
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04, 0x00,
                        0x01, 0x02, 0xCE, 0xFA}));
}

TEST(DxlProtocol, builds_robotis_sync_write_example) {
  const uint8_t ids[2] = {1, 2};
  const uint8_t data[8] = {0x96, 0, 0, 0, 0xAA, 0, 0, 0};  // goal 150 and 170
  Bytes out(64);
  out.resize(
      dxl::build_sync_write(out.data(), out.size(), dxl::kAddrGoalPosition, 4, ids, data, 2));
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00,
                        0x01, 0x96, 0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87}));
}

TEST(DxlProtocol, parses_robotis_status_examples) {
  dxl::PacketParser p;
  const auto pkts = parse_all(
      p,
      {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D,
       // sync read replies: ID 1 at 166, ID 2 at 2079
       0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0,
       0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x08, 0x00, 0x55, 0x00, 0x1F, 0x08, 0x00, 0x00, 0xBA, 0xBE});
  ASSERT_EQ(pkts.size(), 3u);
  EXPECT_EQ(pkts[0].instruction, dxl::kInstStatus);
  EXPECT_EQ(pkts[0].error(), 0);
  EXPECT_EQ(pkts[0].data()[0] | (pkts[0].data()[1] << 8), 1030);  // XM430-W350 model number
  EXPECT_EQ(pkts[0].data()[2], 0x26);                             // firmware 38
  EXPECT_EQ(pkts[1].id, 1);
  EXPECT_EQ(pkts[1].data()[0], 166);
  EXPECT_EQ(pkts[2].id, 2);
  EXPECT_EQ(pkts[2].data()[0] | (pkts[2].data()[1] << 8), 2079);
  EXPECT_EQ(p.stats().packets_ok, 3u);
}

TEST(DxlProtocol, crc_matches_robotis_check_value) {
  const char* s = "123456789";  // CRC-16/BUYPASS check value
  EXPECT_EQ(dxl::crc16(reinterpret_cast<const uint8_t*>(s), 9), 0xFEE8);
}

TEST(DxlProtocol, stuffs_header_pattern_in_params_and_parser_removes_it) {
  const Bytes params = {0x00, 0xFF, 0xFF, 0xFD, 0x01, 0xFF, 0xFF, 0xFD};
  const Bytes pkt = build(3, dxl::kInstWrite, params);
  // Two stuffing bytes: LEN = 1 + 8 + 2 + 2.
  EXPECT_EQ(pkt[5], 13);
  EXPECT_EQ((Bytes(pkt.begin() + 8, pkt.end() - 2)),
            (Bytes{0x00, 0xFF, 0xFF, 0xFD, 0xFD, 0x01, 0xFF, 0xFF, 0xFD, 0xFD}));
  dxl::PacketParser p;
  const auto got = parse_all(p, pkt);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(Bytes(got[0].params.begin(), got[0].params.begin() + got[0].n_params), params);
}

// The stuffed field begins at the instruction: an FF instruction followed by FF FD is the
// header pattern and gets its FD, which the parser must take out again (found by fuzzing).
TEST(DxlProtocol, stuffing_run_that_starts_at_the_instruction_round_trips) {
  const Bytes params = {0xFF, 0xFD, 0x00, 0x01, 0x08};
  const Bytes pkt = build(1, 0xFF, params);
  EXPECT_EQ((Bytes(pkt.begin() + 7, pkt.end() - 2)),
            (Bytes{0xFF, 0xFF, 0xFD, 0xFD, 0x00, 0x01, 0x08}));
  dxl::PacketParser p;
  const auto got = parse_all(p, pkt);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(Bytes(got[0].params.begin(), got[0].params.begin() + got[0].n_params), params);
}

TEST(DxlProtocol, parser_rejects_crc_errors_bad_lengths_garbage_and_missing_stuffing) {
  dxl::PacketParser p;
  Bytes good = build(1, dxl::kInstStatus, {0x00, 0x10, 0x20});
  Bytes bad_crc = good;
  bad_crc.back() ^= 1;
  Bytes too_long = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0xFF, 0xFF};  // LEN 65535
  Bytes too_short = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x02, 0x00};
  // A packet whose params hold FF FF FD unstuffed (CRC valid, so only stuffing catches it).
  Bytes unstuffed = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0xFF, 0xFF, 0xFD};
  const uint16_t crc = dxl::crc16(unstuffed.data(), unstuffed.size());
  unstuffed.push_back(static_cast<uint8_t>(crc));
  unstuffed.push_back(static_cast<uint8_t>(crc >> 8));
  Bytes all = {0x12, 0x34, 0xFF};
  for (const Bytes* b : {&bad_crc, &too_long, &too_short, &unstuffed, &good}) {
    all.insert(all.end(), b->begin(), b->end());
  }
  const auto got = parse_all(p, all);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data()[1], 0x20);
  EXPECT_EQ(p.stats().crc_errors, 1u);
  EXPECT_EQ(p.stats().bad_length, 2u);
  EXPECT_EQ(p.stats().bad_stuffing, 1u);
  EXPECT_GE(p.stats().garbage_bytes, 3u);
}

TEST(DxlDecode, present_block_and_angle_conversions) {
  const uint8_t d[10] = {0xF6, 0xFF, 0, 0, 0, 0, 0x00, 0x0C, 0, 0};  // -10 LSB, 3072 ticks
  const DxlPresent p = decode_present(d);
  EXPECT_EQ(p.current_raw, -10);
  EXPECT_EQ(p.position_ticks, 3072);
  DxlJoint j;
  j.direction = -1;
  EXPECT_NEAR(ticks_to_rad(j, 3072), -pi / 2, 1e-12);
  bool clamped = false;
  EXPECT_EQ(rad_to_ticks(j, -pi / 2, clamped), 3072);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(rad_to_ticks(j, 10.0, clamped),
            2048 - static_cast<int32_t>(std::lround(3.0 * 4096 / (2 * pi))));
  EXPECT_TRUE(clamped);
}

DxlConfig two_servos() {
  DxlConfig c;
  DxlJoint a;
  a.joint = 0;
  a.id = 1;
  DxlJoint b;
  b.joint = 3;
  b.id = 7;
  b.direction = -1;
  b.zero_ticks = 1000;
  c.joints = {a, b};
  c.rate_hz = 200;
  c.reply_timeout_ms = 20;
  return c;
}

SerialLinkConfig bus_link(const std::string& path) {
  SerialLinkConfig lc;
  lc.path = path;
  lc.baud = 1000000;
  return lc;
}

TEST(DxlBusPty, sync_read_gives_signed_currents_and_angles) {
  dev::PtyPair pty;
  dev::DxlEmu emu(pty.master(), {1, 7});
  emu.set_follow_goal(false);
  emu.set_u32(1, dxl::kAddrPresentPosition, 2048 + 1024);  // +90°
  emu.set_u16(1, dxl::kAddrPresentCurrent, 100);           // +0.269 A
  emu.set_u32(7, dxl::kAddrPresentPosition, 1000 - 512);   // reversed: +45°
  emu.set_u16(7, dxl::kAddrPresentCurrent, static_cast<uint16_t>(-200));
  DxlBus bus(two_servos());
  SerialLink link(bus_link(pty.slave_path()), bus);
  link.start();
  JointFeedback fb;
  ASSERT_TRUE(test::wait_until([&] {
    bus.feedback().read(fb);
    return bus.feedback().has_value();
  }));
  EXPECT_EQ(fb.flags, 0u);
  EXPECT_EQ(fb.n_joints, 4);
  EXPECT_NEAR(fb.q_rad[0], pi / 2, 1e-12);
  EXPECT_NEAR(fb.current_A[0], 0.269, 1e-12);
  EXPECT_NEAR(fb.q_rad[3], pi / 4, 1e-12);
  EXPECT_NEAR(fb.current_A[3], 200 * 0.00269, 1e-12);  // direction flips the sign too
  EXPECT_EQ(emu.get_u8(1, dxl::kAddrTorqueEnable), 1);
  EXPECT_EQ(emu.get_u8(7, dxl::kAddrTorqueEnable), 1);
  EXPECT_EQ(bus.stats().crc_errors, 0u);
}

TEST(DxlBusPty, sync_write_sends_calibrated_goal_positions) {
  dev::PtyPair pty;
  dev::DxlEmu emu(pty.master(), {1, 7});
  DxlBus bus(two_servos());
  SerialLink link(bus_link(pty.slave_path()), bus);
  link.start();
  JointCommand cmd;
  cmd.n_joints = 4;
  cmd.q_rad[0] = -pi / 2;
  cmd.q_rad[3] = pi / 2;
  bus.commands().publish(cmd);
  ASSERT_TRUE(test::wait_until([&] {
    return emu.get_u32(1, dxl::kAddrGoalPosition) == 1024 &&
           emu.get_u32(7, dxl::kAddrGoalPosition) == 1000u - 1024u;
  }));
  JointFeedback fb;
  ASSERT_TRUE(test::wait_until([&] {
    bus.feedback().read(fb);
    return std::abs(fb.q_rad[3] - pi / 2) < 1e-9;  // the emulated servo got there
  }));
}

TEST(DxlBusPty, corrupt_silent_and_erroring_servos_are_counted) {
  dev::PtyPair pty;
  dev::DxlEmu emu(pty.master(), {1, 7});
  emu.set_corrupt(7, true);
  DxlBus bus(two_servos());
  SerialLink link(bus_link(pty.slave_path()), bus);
  link.start();
  ASSERT_TRUE(test::wait_until([&] { return bus.stats().crc_errors >= 2; }));
  ASSERT_TRUE(test::wait_until([&] { return bus.stats().timeouts >= 2; }));
  EXPECT_EQ(bus.stats().feedback_ok, 0u);  // never complete: nothing published
  JointFeedback fb;
  EXPECT_FALSE(bus.feedback().read(fb));
  emu.set_corrupt(7, false);
  emu.set_silent(1, true);
  const uint64_t t0 = bus.stats().timeouts;
  ASSERT_TRUE(test::wait_until([&] { return bus.stats().timeouts >= t0 + 2; }));
  emu.set_silent(1, false);
  emu.set_error(7, 0x80);  // hardware alert bit: data still valid, counted
  ASSERT_TRUE(test::wait_until([&] { return bus.stats().feedback_ok >= 2; }));
  EXPECT_GT(bus.stats().status_errors, 0u);
}

}  // namespace
}  // namespace poise::hw
