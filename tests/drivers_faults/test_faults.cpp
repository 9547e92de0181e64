// The fault spec's one parser and FaultyRobot: what each kind does to the frames a driver hands
// the pipeline, the hardware's limits (max_age, device_lost_after), limp and overrun hooks,
// what observe() reports, and no allocation in read/write/observe.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "drivers/faults/faulty_robot.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/config_error.hpp"

namespace {

using namespace poise;
using faults::FaultKind;
using faults::FaultSpec;
using faults::FaultTarget;
using faults::FaultyRobot;
using faults::parse_fault_spec;

constexpr int64_t kMs = 1'000'000;
const std::vector<std::string> kJoints{"LH", "LK", "RH", "RK"};

// A driver whose every frame differs from the last, with fresh stamps; it logs writes and limps.
class FakeRobot final : public RobotIo, public LimpServos {
 public:
  FakeRobot() { limp_calls.reserve(256); }  // the fake's own log must not allocate in the loop
  void read(int64_t t_ns, SensorFrame& f) override {
    ++n_;
    f = SensorFrame{};
    f.current = {t_ns, n_, 3, {}, 0};
    for (int c = 0; c < 3; ++c) f.current.counts[c] = static_cast<uint16_t>(100 + (n_ + c) % 7);
    f.imu.t_rx_ns = t_ns;
    f.imu.gyro_radps = {0.001 * n_, 0, 0};
    f.imu.accel_mps2 = {0, 0, 9.81};
    f.imu.flags = 0;
    f.joints.t_rx_ns = t_ns;
    f.joints.n_joints = 4;
    f.joints.flags = 0;
    for (int j = 0; j < 4; ++j) f.joints.q_rad[j] = 0.1 * j;
  }
  void write(int64_t, const JointCommand&) override { ++writes; }
  void set_servo_limp(int joint, bool limp) override { limp_calls.push_back(limp ? joint : -1 - joint); }
  int writes = 0;
  std::vector<int> limp_calls;

 private:
  uint32_t n_ = 0;
};

FaultSpec spec(const std::string& s) { return parse_fault_spec(s, kJoints); }

void expect_bad(const std::string& s, const std::string& needle) {
  try {
    spec(s);
    ADD_FAILURE() << s << " was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "--fault");
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << "names the spec: " << e.what();
  }
}

TEST(FaultSpec, parses_every_part) {
  FaultSpec f = spec("imu:nan@2.5+0.2");
  EXPECT_EQ(f.target, FaultTarget::kImu);
  EXPECT_EQ(f.kind, FaultKind::kNan);
  EXPECT_DOUBLE_EQ(f.t_s, 2.5);
  EXPECT_DOUBLE_EQ(f.dur_s, 0.2);
  f = spec("servo:RK:limp@1s");
  EXPECT_EQ(f.target, FaultTarget::kServo);
  EXPECT_EQ(f.joint, 3);
  EXPECT_EQ(f.device, "servo:RK");
  EXPECT_LE(f.dur_s, 0.0);  // to the end of the run
  f = spec("current_board:noise@1+0.1,sigma_A=0.25");
  EXPECT_DOUBLE_EQ(f.sigma_A, 0.25);
  f = spec("imu:noise@1+0.1,sigma=0.5");
  EXPECT_DOUBLE_EQ(f.sigma_imu, 0.5);
  f = spec("loop:overrun@1+0.03");
  EXPECT_EQ(f.kind, FaultKind::kOverrun);
  EXPECT_TRUE(faults::is_sensor_fault(spec("servos:stale@1")));
  EXPECT_FALSE(faults::is_sensor_fault(spec("servos:limp@1")));
}

TEST(FaultSpec, bad_specs_are_named) {
  expect_bad("imu", "WHAT:KIND@T");
  expect_bad("imu@1", "WHAT:KIND");
  expect_bad("gps:nan@1", "unknown device 'gps'");
  expect_bad("servo:XX:limp@1", "unknown joint 'XX'");
  expect_bad("imu:melt@1", "unknown kind 'melt'");
  expect_bad("imu:limp@1", "imu cannot be 'limp'");
  expect_bad("servo:LK:stale@1", "servo cannot be 'stale'");
  expect_bad("loop:nan@1", "loop cannot be 'nan'");
  expect_bad("imu:nan@x", "time 'x'");
  expect_bad("imu:nan@-1", "negative");
  expect_bad("imu:nan@1+0", "duration must be positive");
  expect_bad("imu:nan@1+y", "duration 'y'");
  expect_bad("imu:noise@1+0.1", "noise needs sigma=X");
  expect_bad("current_board:noise@1+0.1", "noise needs sigma_A=X");
  expect_bad("imu:noise@1,sigma=-2", "sigma '-2'");
  expect_bad("current_board:noise@1,sigma_A=0", "sigma_A '0'");
  expect_bad("current_board:noise@1,sigma_A=", "sigma_A ''");
  expect_bad("imu:nan@1,sigma=2", "sigma= is for noise only");
  // The old spelling, in one board's ADC counts, is a different current on every board.
  expect_bad("current_board:noise@0+0.3,sigma=20", "the current board's noise is in amps: sigma_A=X");
  expect_bad("imu:noise@1,sigma_A=2", "sigma_A= is the current board's");
  expect_bad("imu:nan@1,colour=red", "unknown option");
  expect_bad("loop:overrun@1", "overrun needs +DUR");
  EXPECT_THROW(faults::check_fault_in_run(spec("imu:nan@3"), 2.0), ConfigError);
  EXPECT_NO_THROW(faults::check_fault_in_run(spec("imu:nan@1"), 2.0));
}

struct Rig {
  FakeRobot robot;
  rt::VirtualClock clock;
  faults::FaultTiming timing;
  std::unique_ptr<FaultyRobot> io;
  explicit Rig(const std::vector<std::string>& specs) {
    std::vector<FaultSpec> v;
    for (const auto& s : specs) v.push_back(spec(s));
    timing.current_max_age_ns = 30 * kMs;
    timing.imu_max_age_ns = 20 * kMs;
    timing.joints_max_age_ns = 30 * kMs;
    timing.device_lost_after_ns = 100 * kMs;
    timing.current_counts_per_A.fill(327.68);
    timing.current_counts_per_A[1] = 16 * 327.68;  // channels of two boards' scales
    io = std::make_unique<FaultyRobot>(robot, v, timing, 1, &robot, &clock);
  }
  SensorFrame at(int64_t ms) {
    SensorFrame f;
    io->read(ms * kMs, f);
    return f;
  }
};

TEST(FaultyRobot, stale_keeps_the_old_sample_which_ages_into_stale) {
  Rig r({"current_board:stale@0.010+0.050"});
  SensorFrame before;
  for (int ms = 0; ms < 10; ++ms) before = r.at(ms);
  for (int ms = 10; ms < 60; ++ms) {
    const SensorFrame f = r.at(ms);
    EXPECT_EQ(f.current.t_rx_ns, before.current.t_rx_ns);
    EXPECT_EQ(f.current.seq, before.current.seq);
    EXPECT_EQ(f.current.counts, before.current.counts);
    EXPECT_EQ((f.current.flags & kSampleStale) != 0, ms - 9 > 30) << ms;
    EXPECT_EQ(f.fault, 0u);  // stale is not a lost device
  }
  const SensorFrame after = r.at(60);
  EXPECT_EQ(after.current.t_rx_ns, 60 * kMs);
  EXPECT_EQ(after.current.flags, 0u);
}

TEST(FaultyRobot, stuck_repeats_values_with_fresh_stamps) {
  Rig r({"imu:stuck@0.005+0.010", "current_board:stuck@0.005+0.010"});
  SensorFrame before;
  for (int ms = 0; ms < 5; ++ms) before = r.at(ms);
  for (int ms = 5; ms < 15; ++ms) {
    const SensorFrame f = r.at(ms);
    EXPECT_EQ(f.imu.t_rx_ns, ms * kMs);
    EXPECT_EQ(f.imu.gyro_radps, before.imu.gyro_radps);
    EXPECT_EQ(f.current.t_rx_ns, ms * kMs);
    EXPECT_NE(f.current.seq, before.current.seq);
    EXPECT_EQ(f.current.counts, before.current.counts);
    EXPECT_EQ(f.imu.flags | f.current.flags, 0u);
  }
}

TEST(FaultyRobot, nan_and_noise) {
  Rig r({"imu:nan@0+0.002", "servo:LK:nan@0+0.002", "current_board:nan@0+0.002",
         "current_board:noise@0.010+0.010,sigma_A=20"});
  SensorFrame f = r.at(0);
  EXPECT_TRUE(std::isnan(f.imu.gyro_radps[0]) && std::isnan(f.imu.accel_mps2[2]));
  EXPECT_TRUE(std::isnan(f.joints.q_rad[1]));
  EXPECT_FALSE(std::isnan(f.joints.q_rad[0]));
  EXPECT_EQ(f.current.counts[0], 0xFFFF);
  int at_full_scale = 0;
  for (int ms = 10; ms < 20; ++ms) {
    f = r.at(ms);
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE(f.current.counts[c], r.timing.current_max_counts);  // an ADC cannot read beyond
      at_full_scale += f.current.counts[c] == r.timing.current_max_counts;
    }
  }
  EXPECT_GT(at_full_scale, 0);
}

// sigma_A is amps on every channel: each channel's counts per ampere make it counts, so a
// channel of 16 times the counts per ampere gets 16 times the counts' spread.
TEST(FaultyRobot, a_current_bursts_sigma_is_amps_on_every_channels_scale) {
  Rig r({"current_board:noise@0+5,sigma_A=0.005"});
  FakeRobot clean;
  double sum_sq[3] = {0, 0, 0};
  const int n = 4000;
  for (int ms = 0; ms < n; ++ms) {
    SensorFrame want;
    clean.read(ms * kMs, want);
    const SensorFrame f = r.at(ms);
    for (int c = 0; c < 3; ++c) {
      const double d = (static_cast<double>(f.current.counts[c]) - want.current.counts[c]) /
                       r.timing.current_counts_per_A[static_cast<std::size_t>(c)];
      sum_sq[c] += d * d;
    }
  }
  for (int c = 0; c < 3; ++c) {
    // Rounding to whole counts adds 1/12 count^2: 0.08 mA at 327.68 counts/A, none at 16x. A
    // sigma taken as counts, or one board's scale on both, would be off by 16x.
    EXPECT_NEAR(std::sqrt(sum_sq[c] / n), 0.005, 0.0003) << "channel " << c;
  }
}

TEST(FaultyRobot, a_current_burst_needs_the_boards_counts_per_ampere) {
  FakeRobot robot;
  rt::VirtualClock clock;
  const faults::FaultTiming unknown;  // counts per ampere not given
  EXPECT_THROW(FaultyRobot(robot, {spec("current_board:noise@0+1,sigma_A=0.1")}, unknown, 1,
                           &robot, &clock),
               ConfigError);
  EXPECT_NO_THROW(FaultyRobot(robot, {spec("imu:noise@0+1,sigma=0.1")}, unknown, 1, &robot, &clock));
}

TEST(FaultyRobot, a_dead_device_is_lost_after_device_lost_after_and_comes_back) {
  Rig r({"imu:dead@0.010+0.200"});
  int lost_from = -1;
  for (int ms = 0; ms < 210; ++ms) {
    const SensorFrame f = r.at(ms);
    if ((f.fault & kDriverFaultDeviceLost) && lost_from < 0) lost_from = ms;
    r.io->observe(ms * kMs, 0, 0, false);
  }
  EXPECT_EQ(lost_from, 110);
  EXPECT_TRUE(r.io->outcome(0).device_lost);
  const SensorFrame back = r.at(210);
  EXPECT_EQ(back.fault, 0u);
  EXPECT_EQ(back.imu.flags, 0u);
}

TEST(FaultyRobot, dead_servos_get_no_commands) {
  Rig r({"servos:dead@0.005+0.005"});
  JointCommand cmd;
  for (int ms = 0; ms < 15; ++ms) {
    r.at(ms);
    r.io->write(ms * kMs, cmd);
  }
  EXPECT_EQ(r.robot.writes, 10);
}

TEST(FaultyRobot, limp_acts_in_the_actuator_and_ends) {
  Rig r({"servo:RH:limp@0.002+0.003", "servos:limp@0.010+0.001"});
  for (int ms = 0; ms < 12; ++ms) r.at(ms);
  const std::vector<int> want{2, -3, 0, 1, 2, 3, -1, -2, -3, -4};
  EXPECT_EQ(r.robot.limp_calls, want);
}

TEST(FaultyRobot, overrun_stalls_the_virtual_clock_once) {
  Rig r({"loop:overrun@0.003+0.030"});
  for (int ms = 0; ms < 10; ++ms) r.at(ms);
  EXPECT_EQ(r.clock.now_ns(), 30 * kMs);
}

TEST(FaultyRobot, observe_reports_detection_reasons_and_recovery) {
  Rig r({"imu:nan@0.100+0.050"});
  for (int ms = 0; ms < 400; ++ms) {
    r.at(ms);
    // As the pipeline would: a reason from 101 ms until 50 ms after the fault's end + 100 ms.
    const uint32_t reasons = (ms >= 101 && ms < 300) ? 1u : 0u;
    const uint32_t health = ms >= 90 ? 8u : 0u;  // present before the fault: not its doing
    r.io->observe(ms * kMs, reasons, ms >= 60 && ms < 90 ? 0u : health, false);
  }
  const faults::FaultOutcome& o = r.io->outcome(0);
  EXPECT_TRUE(o.started && o.ended);
  EXPECT_EQ(o.start_ns, 100 * kMs);
  EXPECT_EQ(o.end_ns, 150 * kMs);
  EXPECT_EQ(o.detected_ns, 101 * kMs);
  EXPECT_EQ(o.reasons_caused, 1u);
  EXPECT_EQ(o.health_caused, 0u);
  EXPECT_TRUE(o.safe_mode_left);
  EXPECT_EQ(o.safe_mode_left_ns, 300 * kMs);
}

TEST(FaultyRobot, read_write_observe_do_not_allocate) {
  Rig r({"imu:nan@0.010+0.010", "current_board:stuck@0.020+0.010", "servos:dead@0.030+0.2",
         "servo:LK:limp@0.040+0.010", "imu:noise@0.05+0.01,sigma=1", "current_board:noise@0.07+0.01,sigma_A=0.1",
         "loop:overrun@0.06+0.002"});
  JointCommand cmd;
  rt::AllocScope scope;
  for (int ms = 0; ms < 300; ++ms) {
    r.at(ms);
    r.io->write(ms * kMs, cmd);
    r.io->observe(ms * kMs, ms % 3 ? 0u : 1u, 0, ms == 62);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
