// ITG-3200 + ADXL345: identity checks, configuration writes, register decoding and scaling,
// and the IO thread's error handling, against a fake i2c bus.
#include <gtest/gtest.h>

#include <numbers>

#include "drivers/imu/i2c_imu.hpp"
#include "drivers/imu/itg3200_adxl345.hpp"
#include "tests/drivers_hw/fake_i2c_bus.hpp"
#include "tests/drivers_hw/wait_until.hpp"

namespace poise::hw {
namespace {

using std::numbers::pi;

// A bus with both chips present and answering their datasheet identities.
void add_chips(test::FakeI2cBus& bus) {
  bus.add_device(0x68);
  bus.add_device(0x53);
  bus.set(0x68, itg3200::kWhoAmI, {0x68});
  bus.set(0x53, adxl345::kDevId, {0xE5});
}

TEST(Itg3200Adxl345, init_checks_identities_and_writes_the_datasheet_configuration) {
  test::FakeI2cBus bus;
  add_chips(bus);
  Itg3200Adxl345 imu(bus, {});
  ASSERT_EQ(imu.init(), Itg3200Adxl345::Status::kOk);
  EXPECT_EQ(bus.get(0x68, 0x3E), 0x01);      // PLL with X gyro
  EXPECT_EQ(bus.get(0x68, 0x15), 4);         // 1 kHz / 5 = 200 Hz
  EXPECT_EQ(bus.get(0x68, 0x16), 0x18 | 3);  // ±2000 °/s, 42 Hz low-pass
  EXPECT_EQ(bus.get(0x53, 0x2C), 0x0B);      // 200 Hz
  EXPECT_EQ(bus.get(0x53, 0x31), 0x0B);      // full resolution, ±16 g
  EXPECT_EQ(bus.get(0x53, 0x2D), 0x08);      // measure
  // Measurement is switched on last, after the format is set.
  EXPECT_EQ(bus.writes(0x53).back(), (std::pair<uint8_t, uint8_t>{0x2D, 0x08}));
}

TEST(Itg3200Adxl345, accepts_either_gyro_address_bit_and_rejects_wrong_chips) {
  test::FakeI2cBus bus;
  add_chips(bus);
  bus.set(0x68, itg3200::kWhoAmI, {0x69});  // AD0 high variant reports bit 0 set
  Itg3200Adxl345 imu(bus, {});
  EXPECT_EQ(imu.init(), Itg3200Adxl345::Status::kOk);
  bus.set(0x68, itg3200::kWhoAmI, {0x12});
  EXPECT_EQ(imu.init(), Itg3200Adxl345::Status::kWrongGyroId);
  bus.set(0x68, itg3200::kWhoAmI, {0x68});
  bus.set(0x53, adxl345::kDevId, {0xE6});
  EXPECT_EQ(imu.init(), Itg3200Adxl345::Status::kWrongAccelId);
  test::FakeI2cBus empty;
  Itg3200Adxl345 none(empty, {});
  EXPECT_EQ(none.init(), Itg3200Adxl345::Status::kBusError);
}

TEST(Itg3200Adxl345, decodes_big_endian_gyro_and_little_endian_accel_to_si) {
  test::FakeI2cBus bus;
  add_chips(bus);
  // temp -13200 (35 °C); gyro x = +1438 (≈100 °/s), y = -1, z = 0x0100
  bus.set(0x68, 0x1B, {0xCC, 0x70, 0x05, 0x9E, 0xFF, 0xFF, 0x01, 0x00});
  // accel x = 256, y = -256, z = 0x0101
  bus.set(0x53, 0x32, {0x00, 0x01, 0x00, 0xFF, 0x01, 0x01});
  Itg3200Adxl345 imu(bus, {});
  ImuRaw raw;
  ASSERT_EQ(imu.read(raw), Itg3200Adxl345::Status::kOk);
  EXPECT_EQ(raw.temp_raw, -13200);
  EXPECT_DOUBLE_EQ(itg3200_temp_C(raw.temp_raw), 35.0);
  EXPECT_EQ(raw.gyro[0], 1438);
  EXPECT_EQ(raw.gyro[1], -1);
  EXPECT_EQ(raw.gyro[2], 256);
  EXPECT_EQ(raw.accel[0], 256);
  EXPECT_EQ(raw.accel[1], -256);
  EXPECT_EQ(raw.accel[2], 257);
  ImuReading r;
  EXPECT_EQ(scale_imu(raw, r), 0u);
  EXPECT_NEAR(r.gyro_radps[0], 1438 / 14.375 * pi / 180, 1e-12);
  EXPECT_NEAR(r.accel_mps2[0], 256 * 0.0039 * 9.80665, 1e-12);
  EXPECT_NEAR(r.accel_mps2[1], -256 * 0.0039 * 9.80665, 1e-12);
}

TEST(Itg3200Adxl345, saturated_gyro_and_impossible_accel_are_out_of_range) {
  ImuRaw raw;
  ImuReading r;
  raw.gyro[1] = INT16_MIN;
  EXPECT_EQ(scale_imu(raw, r), kSampleOutOfRange);
  raw.gyro[1] = 0;
  raw.accel[2] = 4097;
  EXPECT_EQ(scale_imu(raw, r), kSampleOutOfRange);
  raw.accel[2] = -4096;
  EXPECT_EQ(scale_imu(raw, r), 0u);
}

TEST(I2cImu, publishes_time_stamped_readings_and_recovers_from_bus_errors) {
  test::FakeI2cBus bus;
  add_chips(bus);
  bus.set(0x53, 0x32, {0, 0, 0, 0, 0x00, 0x01});  // z = 256 LSB ≈ 1 g
  I2cImuConfig cfg;
  cfg.rate_hz = 500;
  cfg.retry_ms = 5;
  cfg.reinit_after_errors = 3;
  I2cImu imu(cfg, bus);
  imu.start();
  ImuReading r;
  ASSERT_TRUE(test::wait_until([&] {
    imu.readings().read(r);
    return imu.readings().has_value();
  }));
  EXPECT_GT(r.t_rx_ns, 0);
  EXPECT_EQ(r.flags, 0u);
  EXPECT_NEAR(r.accel_mps2[2], 9.79, 0.01);
  bus.set_failing(true);
  ASSERT_TRUE(test::wait_until([&] { return imu.stats().reinits >= 1; }));
  ASSERT_TRUE(test::wait_until([&] { return imu.stats().init_failures >= 1; }));
  bus.set(0x68, itg3200::kPwrMgm, {0});  // "brown-out": registers lost
  bus.set_failing(false);
  const uint64_t n = imu.stats().samples;
  ASSERT_TRUE(test::wait_until([&] { return imu.stats().samples > n + 5; }));
  EXPECT_EQ(bus.get(0x68, itg3200::kPwrMgm), 0x01);  // configured again
  EXPECT_GE(imu.stats().read_errors, 3u);
  imu.stop();
}

TEST(I2cImu, missing_i2c_device_node_is_counted_not_fatal) {
  I2cImuConfig cfg;
  cfg.device = "/nonexistent/i2c-9";
  cfg.retry_ms = 5;
  I2cImu imu(cfg);
  imu.start();
  ASSERT_TRUE(test::wait_until([&] { return imu.stats().open_failures >= 2; }));
  imu.stop();
  EXPECT_EQ(imu.stats().samples, 0u);
}

}  // namespace
}  // namespace poise::hw
