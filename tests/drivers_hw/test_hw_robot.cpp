// HwRobot: configuration (good and bad fields), and the whole robot over pseudo-terminals:
// current board + serial IMU + SSC-32, and a Dynamixel bus; staleness, absence, device loss,
// and that read()/write() allocate nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "drivers/hw/hw_robot.hpp"
#include "drivers/hw/hw_robot_config.hpp"
#include "drivers/hw/link_health.hpp"
#include "drivers/serial/monotonic_clock.hpp"
#include "estimators/model/robot_model.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/config_error.hpp"
#include "tests/drivers_hw/wait_until.hpp"
#include "tools/emu/board_emu.hpp"
#include "tools/emu/dxl_emu.hpp"
#include "tools/emu/pty_pair.hpp"
#include "tools/emu/ssc32_emu.hpp"

namespace poise::hw {
namespace {

namespace dev = poise::emu;

class TempYaml {
 public:
  explicit TempYaml(const std::string& text) {
    char tmpl[] = "/tmp/poise_hw_cfg_XXXXXX.yaml";
    const int fd = mkstemps(tmpl, 5);
    path_ = tmpl;
    ::close(fd);
    std::ofstream(path_) << text;
  }
  ~TempYaml() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

const model::RobotModel& tigerbot() {
  static const model::RobotModel m = model::load_robot_model(
      std::string(POISE_SOURCE_DIR) + "/config/robots/tigerbot/tigerbot.yaml");
  return m;
}

HwRobotConfig load(const std::string& text) {
  TempYaml f(text);
  return load_hw_robot_config(f.path(), tigerbot());
}

// Expects a ConfigError whose field is `field`.
void expect_bad(const std::string& text, const std::string& field) {
  try {
    load(text);
    ADD_FAILURE() << "accepted a bad config; expected an error on " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_FALSE(e.reason().empty());
  }
}

const char* kGood = R"(
hw:
  current_board: {device: /dev/ttyACM0, baud: 115200, protocol: framed, channels: 11,
                  max_age_ms: 40}
  imu: {source: serial, max_age_ms: 20}
  servos:
    kind: ssc32
    device: /dev/ttyUSB0
    rate_hz: 50
)";

TEST(HwRobotConfig, parses_devices_rates_ages_and_calibration) {
  const HwRobotConfig c = load(kGood);
  EXPECT_TRUE(c.board_enabled);
  EXPECT_EQ(c.board_link.path, "/dev/ttyACM0");
  EXPECT_EQ(c.board.protocol, BoardProtocolKind::kFramed);
  EXPECT_EQ(c.board.n_channels, 11);
  EXPECT_EQ(c.current_max_age_ns, 40'000'000);
  EXPECT_EQ(c.imu_source, ImuSource::kSerial);
  EXPECT_EQ(c.imu_max_age_ns, 20'000'000);
  EXPECT_EQ(c.servo_kind, ServoKind::kSsc32);
  EXPECT_EQ(c.ssc32.rate_hz, 50);
}

TEST(HwRobotConfig, takes_ssc32_calibration_from_the_robot_description) {
  const HwRobotConfig c = load("hw:\n  servos: {kind: ssc32, device: /dev/ttyUSB0}\n");
  ASSERT_EQ(c.ssc32.channels.size(), 13u);          // TigerBot's 13 revolute joints
  EXPECT_EQ(c.ssc32.channels[0].channel, 16);       // l_hip_yaw
  EXPECT_EQ(c.ssc32.channels[8].map.sign, -1);      // r_hip_pitch is mirrored
  EXPECT_NEAR(c.ssc32.channels[0].map.us_per_rad, 636.62, 1e-9);
  EXPECT_EQ(c.ssc32.held.size(), 10u);
}

TEST(HwRobotConfig, robot_key_and_unknown_keys_are_rejected) {
  // The description is the program's; a second one here could disagree with it.
  expect_bad("hw:\n  robot: ../robots/tigerbot/tigerbot.yaml\n", "hw.robot");
  expect_bad("hw:\n  device_lost_after: 1000\n", "hw.device_lost_after");
  expect_bad("hw:\n  current_board: {device: /dev/x, chanels: 11}\n", "hw.current_board.chanels");
  expect_bad("hw:\n  imu: {source: i2c, rate: 200}\n", "hw.imu.rate");
  expect_bad("hw:\n  servos: {kind: ssc32, device: /dev/y, joints: []}\n", "hw.servos.joints");
  expect_bad("hw:\n  servos: {kind: dynamixel, device: /dev/y, joints: [{id: 1, min_rad: 0}]}\n",
             "hw.servos.joints[0].min_rad");
}

TEST(HwRobotConfig, dynamixel_joints) {
  const HwRobotConfig c = load(R"(
servos:
  kind: dynamixel
  device: /dev/ttyUSB1
  baud: 1000000
  max_age_ms: 15
  joints: [{joint: 0, id: 1}, {joint: 1, id: 2, direction: -1, zero_ticks: 1900}]
)");
  EXPECT_EQ(c.servo_kind, ServoKind::kDynamixel);
  EXPECT_EQ(c.servo_link.baud, 1000000);
  ASSERT_EQ(c.dxl.joints.size(), 2u);
  EXPECT_EQ(c.dxl.joints[1].zero_ticks, 1900);
  EXPECT_EQ(c.joints_max_age_ns, 15'000'000);
}

TEST(HwRobotConfig, every_bad_field_is_a_config_error_naming_it) {
  expect_bad("hw:\n  current_board: {device: /dev/x, baud: 12345}\n", "hw.current_board.baud");
  expect_bad("hw:\n  current_board: {device: /dev/x, protocol: morse}\n",
             "hw.current_board.protocol");
  expect_bad("hw:\n  current_board: {device: /dev/x, channels: 17}\n", "hw.current_board.channels");
  expect_bad("hw:\n  current_board: {baud: 115200}\n", "hw.current_board.device");
  expect_bad("hw:\n  current_board: {device: /dev/x, max_age_ms: -3}\n",
             "hw.current_board.max_age_ms");
  expect_bad("hw:\n  current_board: {device: /dev/x, channels: eleven}\n",
             "hw.current_board.channels");
  expect_bad("hw:\n  current_board: {device: /dev/x, protocol: legacy}\n  imu: {source: serial}\n",
             "hw.imu.source");
  expect_bad("hw:\n  imu: {source: i2c, gyro_address: 0x50}\n", "hw.imu.gyro_address");
  expect_bad("hw:\n  current_board: {device: /dev/x, protocol: legacy, poll_hz: 900}\n",
             "hw.current_board.poll_hz");
  expect_bad("hw:\n  current_board: {device: /dev/x, channels: 9}\n", "hw.current_board.channels");
  expect_bad("hw:\n  servos: {kind: dynamixel, device: /dev/y, joints: [{joint: 13, id: 1}]}\n",
             "hw.servos.joints[0].joint");
  expect_bad("hw:\n  servos: {kind: dynamixel, device: /dev/y, joints: [{direction: 0}]}\n",
             "hw.servos.joints[0].direction");
  expect_bad("hw:\n  servos: {kind: dynamixel, device: /dev/y, joints: [{id: 1}, {id: 1}]}\n",
             "hw.servos.joints");
  expect_bad("hw:\n  servos: {kind: stepper}\n", "hw.servos.kind");
  expect_bad("hw: [1, 2]\n", "hw");
}

TEST(HwRobotConfig, ssc32_rate_that_overruns_the_line_is_rejected) {
  // TigerBot's 13 channels (6 of them two-digit) with the held servos in the first move: the
  // line at 115200 baud fits at most about 106 Hz of moves; 80 % of that is the limit.
  EXPECT_NO_THROW(load("servos: {kind: ssc32, device: /dev/y, rate_hz: 50}\n"));
  expect_bad("servos: {kind: ssc32, device: /dev/y, rate_hz: 100}\n", "hw.servos.rate_hz");
  EXPECT_NO_THROW(load("servos: {kind: ssc32, device: /dev/y, baud: 230400, rate_hz: 100}\n"));
}

TEST(HwRobotConfig, unreadable_file_is_a_config_error) {
  EXPECT_THROW(load_hw_robot_config("/nonexistent/hw.yaml", tigerbot()), ConfigError);
}

// The whole robot: board (framed, with IMU frames) and SSC-32, each on its own pty.
class HwRobotPty : public ::testing::Test {
 protected:
  HwRobotPty() : board_emu_(board_pty_.master(), 11, 5, true), servo_emu_(servo_pty_.master()) {
    board_emu_.set_counts({100, 200, 300});
    board_emu_.set_imu_raw({0, 0, 0, 0, 0, 256});
  }
  HwRobotConfig config() {
    HwRobotConfig c;
    c.board_enabled = true;
    c.board_link.path = board_pty_.slave_path();
    c.board_link.reopen_interval_ms = 10;
    c.board.n_channels = 11;
    c.board.silence_timeout_ms = 1000;
    c.current_max_age_ns = 60'000'000;
    c.imu_source = ImuSource::kSerial;
    c.imu_max_age_ns = 60'000'000;
    c.servo_kind = ServoKind::kSsc32;
    c.servo_link.path = servo_pty_.slave_path();
    Ssc32Channel ch;
    ch.joint = 1;
    ch.channel = 5;
    c.ssc32.channels = {ch};
    c.ssc32.rate_hz = 100;
    c.device_lost_after_ns = 100'000'000;
    return c;
  }
  // Reads the robot until a fresh current sample arrives (false if none comes in time).
  static bool read_until_fresh(HwRobot& robot, SensorFrame& f) {
    return test::wait_until([&] {
      robot.read(monotonic_ns(), f);
      return f.current.flags == 0;
    });
  }
  dev::PtyPair board_pty_, servo_pty_;
  dev::BoardEmu board_emu_;
  dev::Ssc32Emu servo_emu_;
};

TEST_F(HwRobotPty, reads_fresh_samples_and_writes_servos_without_allocating) {
  ASSERT_TRUE(rt::alloc_counting_active());
  HwRobot robot(config());
  robot.activate();
  SensorFrame f;
  ASSERT_TRUE(test::wait_until([&] {
    robot.read(monotonic_ns(), f);
    return f.current.flags == 0 && f.imu.flags == 0;
  }));
  EXPECT_EQ(f.current.counts[2], 300);
  EXPECT_NEAR(f.imu.accel_mps2[2], 9.79, 0.01);
  EXPECT_EQ(f.joints.flags, kSampleMissing);  // hobby servos report nothing
  EXPECT_EQ(f.fault, kDriverFaultNone);
  JointCommand cmd;
  cmd.n_joints = 2;
  cmd.q_rad[1] = 0.5;
  // The RT side: many cycles of read + write, counted allocations must be zero.
  uint64_t fresh = 0;
  {
    rt::AllocScope scope;
    for (int i = 0; i < 2000; ++i) {
      robot.read(monotonic_ns(), f);
      fresh += f.current.flags == 0 ? 1 : 0;
      cmd.t_ns = monotonic_ns();
      robot.write(cmd.t_ns, cmd);
      if (i % 100 == 0) usleep(1000);
    }
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_GT(fresh, 0u);
  const int expect_pw = 1500 + static_cast<int>(std::lround(0.5 * 2000.0 / 3.14159265358979));
  ASSERT_TRUE(test::wait_until([&] { return servo_emu_.pulse(5) == expect_pw; }));
  robot.deactivate();
}

TEST_F(HwRobotPty, silent_board_goes_stale_then_recovers) {
  HwRobot robot(config());
  robot.activate();
  SensorFrame f;
  ASSERT_TRUE(read_until_fresh(robot, f));
  board_emu_.set_silent(true);
  ASSERT_TRUE(test::wait_until([&] {
    robot.read(monotonic_ns(), f);
    return (f.current.flags & kSampleStale) && (f.imu.flags & kSampleStale);
  }));
  EXPECT_EQ(f.current.counts[2], 300);   // the last value, marked stale
  EXPECT_EQ(f.fault, kDriverFaultNone);  // still plugged in
  EXPECT_GE(robot.sample_stats().current_stale, 1u);
  EXPECT_GE(robot.sample_stats().imu_stale, 1u);
  EXPECT_EQ(robot.sample_stats().board_lost, 0u);
  board_emu_.set_silent(false);
  ASSERT_TRUE(read_until_fresh(robot, f));
}

TEST_F(HwRobotPty, link_health_line_changes_with_the_link_and_counters_reach_the_list) {
  HwRobot robot(config());
  robot.activate();
  SensorFrame f;
  ASSERT_TRUE(test::wait_until([&] {
    robot.read(monotonic_ns(), f);
    // The servo port opens on its own IO thread; fresh sensors say nothing about it.
    return f.current.flags == 0 && f.imu.flags == 0 && robot.servo_link()->connected();
  }));
  LinkHealthMonitor health(robot);
  robot.read(monotonic_ns(), f);
  std::string line;
  EXPECT_TRUE(health.poll(line));  // the first poll always says
  EXPECT_EQ(health.state(), "current_board up; imu fresh; ssc32 up") << line;
  robot.read(monotonic_ns(), f);
  EXPECT_FALSE(health.poll(line)) << line;  // nothing changed
  // A frame with a wrong CRC is rejected, and the line says so: sync, type, sequence,
  // 11 channels, their counts, then a CRC of zero (not the frame's).
  std::vector<uint8_t> bad = {0xA5, 0x5A, 0x01, 0x00, 0x00, 0x0B};
  for (int i = 0; i < 22; ++i) bad.push_back(0x01);
  bad.push_back(0x00);
  bad.push_back(0x00);
  board_emu_.send_raw(bad);
  ASSERT_TRUE(test::wait_until([&] { return rejected_frames(robot.current_board()->stats()) > 0; }))
      << "no frame rejected";
  EXPECT_TRUE(health.poll(line));
  EXPECT_NE(health.state().find("current_board up rejecting"), std::string::npos) << line;
  std::vector<LinkCounter> counters;
  robot.link_counters(counters);
  uint64_t rejected = 0, frames = 0;
  for (const LinkCounter& c : counters) {
    if (c.device == "current_board" && c.name == "rejected") rejected = c.value;
    if (c.device == "current_board" && c.name == "frames") frames = c.value;
  }
  EXPECT_EQ(rejected, rejected_frames(robot.current_board()->stats()));
  EXPECT_GT(frames, 0u);
  // Unplugged: the line says the board is down.
  board_emu_.stop();
  board_pty_.close_master();
  ASSERT_TRUE(test::wait_until([&] { return !robot.board_link()->connected(); }));
  EXPECT_TRUE(health.poll(line));
  EXPECT_EQ(health.state().rfind("current_board down", 0), 0u) << line;
}

TEST_F(HwRobotPty, staleness_follows_the_loop_time_given) {
  HwRobot robot(config());
  robot.activate();
  SensorFrame f;
  ASSERT_TRUE(read_until_fresh(robot, f));
  robot.read(f.current.t_rx_ns + 60'000'000, f);  // exactly at the limit: still fresh
  EXPECT_EQ(f.current.flags & kSampleStale, 0u);
  robot.read(f.current.t_rx_ns + 60'000'001, f);
  EXPECT_NE(f.current.flags & kSampleStale, 0u);
}

TEST_F(HwRobotPty, unplugged_board_is_stale_then_a_device_lost_fault) {
  HwRobot robot(config());
  robot.activate();
  SensorFrame f;
  ASSERT_TRUE(read_until_fresh(robot, f));
  board_emu_.stop();
  board_pty_.close_master();
  ASSERT_TRUE(test::wait_until([&] {
    robot.read(monotonic_ns(), f);
    return (f.fault & kDriverFaultDeviceLost) != 0;
  }));
  EXPECT_NE(f.current.flags & kSampleStale, 0u);
  EXPECT_EQ(robot.board_link()->stats().disconnects, 1u);
  EXPECT_EQ(robot.sample_stats().board_lost, 1u);
  EXPECT_EQ(robot.sample_stats().board_back, 0u);
}

TEST(HwRobotMissing, no_data_ever_is_missing_not_stale) {
  dev::PtyPair pty;  // a board that never says anything
  HwRobotConfig c;
  c.board_enabled = true;
  c.board_link.path = pty.slave_path();
  c.imu_source = ImuSource::kSerial;
  HwRobot robot(c);
  robot.activate();
  SensorFrame f;
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  robot.read(monotonic_ns(), f);
  EXPECT_EQ(f.current.flags, kSampleMissing);
  EXPECT_EQ(f.imu.flags, kSampleMissing);
  EXPECT_EQ(f.joints.flags, kSampleMissing);
  EXPECT_EQ(robot.sample_stats().current_missing, 1u);
  EXPECT_EQ(robot.sample_stats().imu_missing, 1u);
}

TEST(HwRobotDynamixel, joint_feedback_flows_and_goes_stale_when_the_bus_dies) {
  dev::PtyPair pty;
  auto emu = std::make_unique<dev::DxlEmu>(pty.master(), std::vector<uint8_t>{1, 2});
  emu->set_follow_goal(false);
  emu->set_u32(2, dxl::kAddrPresentPosition, 2048 + 512);
  HwRobotConfig c;
  c.servo_kind = ServoKind::kDynamixel;
  c.servo_link.path = pty.slave_path();
  c.servo_link.baud = 1000000;
  DxlJoint a, b;
  a.joint = 0;
  a.id = 1;
  b.joint = 1;
  b.id = 2;
  c.dxl.joints = {a, b};
  c.dxl.rate_hz = 200;
  c.dxl.reply_timeout_ms = 20;
  c.joints_max_age_ns = 80'000'000;
  HwRobot robot(c);
  robot.activate();
  SensorFrame f;
  ASSERT_TRUE(test::wait_until([&] {
    robot.read(monotonic_ns(), f);
    return f.joints.flags == 0;
  }));
  EXPECT_NEAR(f.joints.q_rad[1], 3.14159265358979 / 4, 1e-9);
  emu->set_silent(1, true);
  ASSERT_TRUE(test::wait_until([&] {
    robot.read(monotonic_ns(), f);
    return (f.joints.flags & kSampleStale) != 0;
  }));
}

}  // namespace
}  // namespace poise::hw

namespace poise::hw {
namespace {

TEST(HwRobotConfig, shipped_tigerbot_configs_load) {
  for (const char* f : {"/config/hw/tigerbot_hw.yaml", "/config/hw/tigerbot_emu_hw.yaml"}) {
    const HwRobotConfig c = load_hw_robot_config(std::string(POISE_SOURCE_DIR) + f, tigerbot());
    EXPECT_TRUE(c.board_enabled) << f;
    EXPECT_EQ(c.board.n_channels, 11) << f;
    EXPECT_EQ(c.servo_kind, ServoKind::kSsc32) << f;
    EXPECT_EQ(c.ssc32.channels.size(), 13u) << f;
    EXPECT_EQ(c.ssc32.held.size(), 10u) << f;
  }
}

}  // namespace
}  // namespace poise::hw
