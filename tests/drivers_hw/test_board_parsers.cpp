// The current board's legacy and framed parsers on byte streams (no serial line).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "drivers/current_board/framed_parser.hpp"
#include "drivers/current_board/legacy_parser.hpp"
#include "drivers/firmware/frame_format.hpp"

namespace poise::hw {
namespace {

struct Collect final : FramedSink {
  std::vector<CurrentCounts> currents;
  std::vector<RawImuFrame> imu;
  int rejects = 0;
  void on_currents(const CurrentCounts& c) override { currents.push_back(c); }
  void on_imu(const RawImuFrame& f) override { imu.push_back(f); }
  void on_reject(bool out_of_range) override {
    ++rejects;
    range_rejects += out_of_range ? 1 : 0;
  }
  int range_rejects = 0;
};

std::vector<uint8_t> frame(uint16_t seq, const std::vector<uint16_t>& v,
                           uint8_t type = fw::kTypeCurrents) {
  std::vector<uint8_t> out(520);  // GCC cannot see that n <= 16 here
  out.resize(fw::encode_frame(out.data(), type, seq, v.data(), static_cast<uint8_t>(v.size())));
  return out;
}

void feed(FramedParser& p, const std::vector<uint8_t>& bytes, Collect& sink) {
  for (uint8_t b : bytes) p.push(b, sink);
}

int feed_legacy(LegacyParser& p, const std::string& s, std::vector<CurrentCounts>& out) {
  int errors = 0;
  for (char ch : s) {
    CurrentCounts c;
    const auto r = p.push(static_cast<uint8_t>(ch), c);
    if (r == LegacyParser::Result::kLine) out.push_back(c);
    if (r == LegacyParser::Result::kError) ++errors;
  }
  return errors;
}

TEST(LegacyParser, decodes_four_digit_counts_in_channel_order) {
  LegacyParser p(3);
  std::vector<CurrentCounts> got;
  EXPECT_EQ(feed_legacy(p, "100010232023\r\n", got), 0);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].n_channels, 3);
  EXPECT_EQ(got[0].counts[0], 0);
  EXPECT_EQ(got[0].counts[1], 23);
  EXPECT_EQ(got[0].counts[2], 1023);
  EXPECT_EQ(p.stats().lines_ok, 1u);
}

TEST(LegacyParser, accepts_bare_line_feed_terminator) {
  LegacyParser p(1);
  std::vector<CurrentCounts> got;
  feed_legacy(p, "1500\n", got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].counts[0], 500);
}

TEST(LegacyParser, rejects_each_malformation_by_cause_and_resyncs) {
  LegacyParser p(2);
  std::vector<CurrentCounts> got;
  EXPECT_EQ(feed_legacy(p, "10a01000\r\n", got), 1);    // wrong digit
  EXPECT_EQ(feed_legacy(p, "100010\r\n", got), 1);      // truncated
  EXPECT_EQ(feed_legacy(p, "1000100010\r\n", got), 1);  // over-long
  EXPECT_EQ(feed_legacy(p, "09991000\r\n", got), 1);    // value below 1000
  EXPECT_EQ(feed_legacy(p, "10002024\r\n", got), 1);    // value above 2023
  EXPECT_EQ(feed_legacy(p, "1000\r1000\r\n", got), 1);  // stray CR inside
  EXPECT_EQ(feed_legacy(p, "10011002\r\n", got), 0);    // and then a good line
  EXPECT_EQ(p.stats().bad_digit, 2u);
  EXPECT_EQ(p.stats().truncated, 1u);
  EXPECT_EQ(p.stats().overlong, 1u);
  EXPECT_EQ(p.stats().out_of_range, 2u);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].counts[0], 1);
  EXPECT_EQ(got[0].counts[1], 2);
}

TEST(LegacyParser, endless_garbage_without_newline_uses_bounded_memory) {
  LegacyParser p(16);
  std::vector<CurrentCounts> got;
  feed_legacy(p, std::string(100000, '7'), got);
  EXPECT_EQ(feed_legacy(p, "\n", got), 1);
  EXPECT_EQ(p.stats().overlong, 1u);
}

TEST(LegacyParser, reset_mid_line_counts_truncated) {
  LegacyParser p(2);
  std::vector<CurrentCounts> got;
  feed_legacy(p, "1000", got);
  p.reset();
  feed_legacy(p, "10001000\r\n", got);
  EXPECT_EQ(p.stats().truncated, 1u);
  EXPECT_EQ(got.size(), 1u);
}

TEST(FramedParser, decodes_current_and_imu_frames) {
  FramedParser p(3);
  Collect s;
  feed(p, frame(7, {1, 512, 1023}), s);
  feed(p, frame(0, {0xFFFF, 2, 3, 4, 5, 0x8000}, fw::kTypeImu), s);
  ASSERT_EQ(s.currents.size(), 1u);
  EXPECT_EQ(s.currents[0].seq, 7u);
  EXPECT_EQ(s.currents[0].n_channels, 3);
  EXPECT_EQ(s.currents[0].counts[1], 512);
  ASSERT_EQ(s.imu.size(), 1u);
  EXPECT_EQ(s.imu[0].gyro_raw[0], -1);
  EXPECT_EQ(s.imu[0].accel_raw[2], -32768);
  EXPECT_EQ(s.rejects, 0);
}

TEST(FramedParser, skips_garbage_between_frames) {
  FramedParser p(2);
  Collect s;
  feed(p, {0x00, 0xA5, 0x11, 0x5A, 0xA5, 0xA5}, s);  // junk including lone sync bytes
  feed(p, frame(1, {5, 6}), s);
  EXPECT_EQ(s.currents.size(), 1u);
  EXPECT_EQ(p.stats().garbage_bytes, 6u);
}

TEST(FramedParser, crc_error_rejects_frame_and_next_frame_still_decodes) {
  FramedParser p(2);
  Collect s;
  auto bad = frame(1, {5, 6});
  bad[7] ^= 0x01;
  feed(p, bad, s);
  feed(p, frame(2, {7, 8}), s);
  EXPECT_EQ(p.stats().crc_errors, 1u);
  ASSERT_EQ(s.currents.size(), 1u);
  EXPECT_EQ(s.currents[0].counts[0], 7);
}

TEST(FramedParser, finds_frame_that_starts_inside_a_truncated_one) {
  FramedParser p(2);
  Collect s;
  auto cut = frame(1, {5, 6});
  cut.resize(5);  // header cut short, then a whole frame follows
  feed(p, cut, s);
  feed(p, frame(2, {7, 8}), s);
  ASSERT_EQ(s.currents.size(), 1u);
  EXPECT_EQ(s.currents[0].seq, 2u);
}

TEST(FramedParser, overlong_channel_count_is_a_bad_header) {
  FramedParser p(2);
  Collect s;
  feed(p, {0xA5, 0x5A, 0x01, 0, 0, 17}, s);
  feed(p, {0xA5, 0x5A, 0x09, 0, 0, 1}, s);  // unknown type
  feed(p, frame(3, {1, 1}), s);
  EXPECT_EQ(p.stats().bad_header, 2u);
  EXPECT_EQ(s.currents.size(), 1u);
}

TEST(FramedParser, rejects_counts_above_1023_and_wrong_channel_count) {
  FramedParser p(2);
  Collect s;
  feed(p, frame(1, {5, 1024}), s);
  feed(p, frame(2, {5, 6, 7}), s);
  EXPECT_EQ(p.stats().out_of_range, 1u);
  EXPECT_EQ(p.stats().channel_mismatch, 1u);
  EXPECT_EQ(s.rejects, 2);
  EXPECT_EQ(s.range_rejects, 1);
  EXPECT_TRUE(s.currents.empty());
}

TEST(FramedParser, counts_sequence_gaps_across_wrap) {
  FramedParser p(1);
  Collect s;
  feed(p, frame(65534, {1}), s);
  feed(p, frame(1, {1}), s);  // 65535 and 0 missing
  EXPECT_EQ(p.stats().seq_gaps, 2u);
}

TEST(FramedParser, reset_mid_frame_counts_truncated) {
  FramedParser p(1);
  Collect s;
  auto f = frame(1, {1});
  f.resize(7);
  feed(p, f, s);
  p.reset();
  EXPECT_EQ(p.stats().truncated, 1u);
  feed(p, frame(2, {1}), s);
  EXPECT_EQ(s.currents.size(), 1u);
}

}  // namespace
}  // namespace poise::hw
