// The board firmware's framing and ADC scheduling, built for the host.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "drivers/firmware/adc_scheduler.hpp"
#include "drivers/firmware/board_protocol.hpp"
#include "drivers/firmware/frame_format.hpp"
#include "drivers/firmware/legacy_format.hpp"

namespace poise::fw {
namespace {

TEST(FirmwareCrc, matches_the_ccitt_false_check_value) {
  const char* s = "123456789";
  EXPECT_EQ(crc16_ccitt_false(reinterpret_cast<const uint8_t*>(s), 9), 0x29B1);
}

TEST(FirmwareFrame, encodes_header_values_little_endian_and_crc) {
  const uint16_t v[3] = {0x0102, 1023, 0};
  uint8_t out[kMaxFrameBytes] = {};
  ASSERT_EQ(encode_frame(out, kTypeCurrents, 0xBEEF, v, 3), 6 + 2 * 3 + 2);
  const uint8_t expect[] = {0xA5, 0x5A, 0x01, 0xEF, 0xBE, 3, 0x02, 0x01, 0xFF, 0x03, 0, 0};
  EXPECT_EQ(std::memcmp(out, expect, sizeof expect), 0);
  const uint16_t crc = crc16_ccitt_false(out + 2, 10);
  EXPECT_EQ(out[12], crc & 0xFF);
  EXPECT_EQ(out[13], crc >> 8);
}

TEST(FirmwareFrame, refuses_invalid_value_counts) {
  uint16_t v[17] = {};
  uint8_t out[64];
  EXPECT_EQ(encode_frame(out, kTypeCurrents, 0, v, 0), 0);
  EXPECT_EQ(encode_frame(out, kTypeCurrents, 0, v, 17), 0);
  EXPECT_EQ(encode_frame(out, kTypeImu, 0, v, 5), 0);
  EXPECT_EQ(encode_frame(out, 0x7, 0, v, 1), 0);
  EXPECT_EQ(encode_frame(out, kTypeImu, 0, v, 6), 20);
}

TEST(FirmwareLegacy, replies_count_plus_1000_as_four_digits_then_cr_lf) {
  const uint16_t counts[4] = {0, 5, 1023, 2000};  // 2000 is impossible: sent as 1023
  uint8_t out[32] = {};
  const uint8_t len = encode_legacy_reply(out, counts, 4);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), len), "1000100520232023\r\n");
}

TEST(FirmwareAdc, discards_first_conversion_after_mux_switch_and_averages) {
  const uint8_t pins[3] = {4, 0, 9};
  AdcScheduler s(pins, 3, 4);
  EXPECT_EQ(s.sweep_period_us(), 3u * 5u * kAdcConversionUs);
  // Per channel: one discarded (999, would spoil the mean) then four samples.
  const uint16_t per_ch[3][4] = {{10, 11, 12, 13}, {500, 500, 501, 501}, {1023, 1023, 1023, 1020}};
  bool done = false;
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(s.current_pin(), pins[c]);
    EXPECT_FALSE(s.on_conversion(999));
    for (int k = 0; k < 4; ++k) done = s.on_conversion(per_ch[c][k]);
  }
  EXPECT_TRUE(done);
  EXPECT_EQ(s.sweeps(), 1u);
  EXPECT_EQ(s.snapshot()[0], 12);    // 46/4 = 11.5, rounded
  EXPECT_EQ(s.snapshot()[1], 501);   // 2002/4 = 500.5, rounded
  EXPECT_EQ(s.snapshot()[2], 1022);  // 4089/4 = 1022.25
  EXPECT_EQ(s.current_pin(), 4);     // back to the first channel
}

TEST(FirmwareAdc, snapshot_only_changes_at_the_end_of_a_sweep) {
  const uint8_t pins[2] = {0, 1};
  AdcScheduler s(pins, 2, 1);
  for (int i = 0; i < 4; ++i) s.on_conversion(100);  // discard, ch0, discard, ch1
  ASSERT_EQ(s.sweeps(), 1u);
  s.on_conversion(0);
  s.on_conversion(700);  // ch0 of the next sweep
  EXPECT_EQ(s.snapshot()[0], 100);
}

TEST(FirmwareAdc, eleven_channels_sweep_fits_a_100_hz_frame) {
  uint8_t pins[11];
  for (uint8_t i = 0; i < 11; ++i) pins[i] = i;
  AdcScheduler s(pins, 11, 4);
  EXPECT_EQ(s.sweep_period_us(), 5720u);
  EXPECT_LT(s.sweep_period_us(), 10000u);
}

TEST(FirmwareFrameClock, fires_every_period_without_drift_across_wrap) {
  FrameClock c(10);
  int fired = 0;
  for (uint32_t t = 0; t < 70000; ++t) fired += c.due(static_cast<uint16_t>(t)) ? 1 : 0;
  EXPECT_EQ(fired, 7000);
  EXPECT_EQ(c.skipped(), 0u);
}

TEST(FirmwareFrameClock, counts_skipped_frames_when_late) {
  FrameClock c(10);
  EXPECT_TRUE(c.due(0));
  EXPECT_TRUE(c.due(35));  // 10, 20, 30 were due: one sent now, two skipped
  EXPECT_EQ(c.skipped(), 2u);
  EXPECT_FALSE(c.due(39));
  EXPECT_TRUE(c.due(40));
}

// What the board's paced ADC sweeps start from: ticks left until the frame, 0 once due,
// across the 16-bit wrap.
TEST(FirmwareFrameClock, ticks_to_next_count_down_to_the_due_frame_across_wrap) {
  FrameClock c(10);
  ASSERT_TRUE(c.due(0));
  EXPECT_EQ(c.ticks_to_next(0), 10);
  EXPECT_EQ(c.ticks_to_next(7), 3);
  EXPECT_EQ(c.ticks_to_next(10), 0);  // due
  EXPECT_EQ(c.ticks_to_next(12), 0);  // overdue
  for (uint16_t t = 1; t < 65530; ++t) (void)c.due(t);
  EXPECT_EQ(c.ticks_to_next(65525), 5);
  ASSERT_TRUE(c.due(65530));  // the next frame is due at 65540, i.e. tick 4 after the wrap
  EXPECT_EQ(c.ticks_to_next(65535), 5);
  EXPECT_EQ(c.ticks_to_next(0), 4);
  EXPECT_EQ(c.ticks_to_next(4), 0);
  EXPECT_EQ(c.skipped(), 0u);
}

TEST(FirmwareBoardProtocol, answers_polls_and_streams_only_after_start) {
  BoardProtocol p(2, 10);
  const uint16_t counts[2] = {1, 2};
  uint8_t out[kBoardTxBytes];
  EXPECT_EQ(p.on_tick(0, counts, nullptr, out), 0);
  EXPECT_EQ(p.on_host_byte('?', counts, out), 10);
  EXPECT_EQ(p.on_host_byte('F', counts, out), 0);
  EXPECT_EQ(p.on_tick(0, counts, nullptr, out), frame_bytes(2));
  const int16_t imu[6] = {1, -1, 2, -2, 3, -3};
  EXPECT_EQ(p.on_tick(10, counts, imu, out), frame_bytes(2) + frame_bytes(6));
  EXPECT_EQ(out[frame_bytes(2) + 2], kTypeImu);
  EXPECT_EQ(p.on_host_byte('S', counts, out), 0);
  EXPECT_EQ(p.on_tick(20, counts, nullptr, out), 0);
}

}  // namespace
}  // namespace poise::fw

#include "drivers/firmware/imu_registers.hpp"
#include "drivers/imu/itg3200_adxl345.hpp"

namespace poise::fw {
namespace {

TEST(FirmwareImu, register_map_agrees_with_the_host_driver) {
  namespace h = poise::hw;
  EXPECT_EQ(imu::kItgAddr, h::itg3200::kAddrAd0Low);
  EXPECT_EQ(imu::kItgWhoAmI, h::itg3200::kWhoAmI);
  EXPECT_EQ(imu::kItgSmplrtDiv, h::itg3200::kSmplrtDiv);
  EXPECT_EQ(imu::kItgDlpfFs, h::itg3200::kDlpfFs);
  EXPECT_EQ(imu::kItgGyroXoutH, h::itg3200::kGyroXoutH);
  EXPECT_EQ(imu::kItgPwrMgm, h::itg3200::kPwrMgm);
  EXPECT_EQ(imu::kItgDlpfFs2000Hz42, h::itg3200::kFsSel2000 | 3);
  EXPECT_EQ(imu::kAdxlAddr, h::adxl345::kAddrAltLow);
  EXPECT_EQ(imu::kAdxlDevId, h::adxl345::kDevId);
  EXPECT_EQ(imu::kAdxlBwRate, h::adxl345::kBwRate);
  EXPECT_EQ(imu::kAdxlPowerCtl, h::adxl345::kPowerCtl);
  EXPECT_EQ(imu::kAdxlDataFormat, h::adxl345::kDataFormat);
  EXPECT_EQ(imu::kAdxlDataX0, h::adxl345::kDataX0);
  EXPECT_EQ(imu::kAdxlId, h::adxl345::kDeviceId);
  EXPECT_EQ(imu::kAdxlFullRes16g, h::adxl345::kFullRes16g);
  EXPECT_EQ(imu::kAdxlMeasure, h::adxl345::kMeasure);
}

TEST(FirmwareImu, raw_decoding_matches_the_host_driver) {
  const uint8_t gyro8[8] = {0, 0, 0x05, 0x9E, 0xFF, 0xFE, 0x80, 0x00};  // temp, then x, y, z
  const uint8_t accel[6] = {0x00, 0x01, 0x00, 0xFF, 0x34, 0x12};
  int16_t fw_raw[6];
  imu::decode_raw(gyro8 + 2, accel, fw_raw);
  const poise::hw::ImuRaw host = poise::hw::decode_itg3200_adxl345(gyro8, accel);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(fw_raw[i], host.gyro[i]);
    EXPECT_EQ(fw_raw[3 + i], host.accel[i]);
  }
  EXPECT_EQ(fw_raw[2], -32768);
  EXPECT_EQ(fw_raw[5], 0x1234);
}

}  // namespace
}  // namespace poise::fw
