// The simulated servos and the SSC-32 driver, driven with the same command sequence, must put
// the same pulse on every servo: one angle-to-pulse mapping, one NaN behaviour. The sequence
// sweeps every joint over its whole URDF range (all joints at once: each channel's mapping is
// its own), with NaN commands in between. Run on TigerBot's description as shipped and on a
// calibrated one (knee servos mounted with their neutral at 0.6 rad), where a clamp in one
// driver that the other does not have shows at once.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/hw/hw_robot_config.hpp"
#include "drivers/sim/sim_config.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "drivers/ssc32/ssc32.hpp"
#include "estimators/model/robot_model.hpp"
#include "tests/drivers_hw/wait_until.hpp"
#include "tools/emu/pty_pair.hpp"
#include "tools/emu/ssc32_emu.hpp"

namespace poise {
namespace {

namespace fs = std::filesystem;

const std::string kSource = POISE_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A robot YAML (and a sim YAML naming it) in a fresh folder: TigerBot's, with the knees' servo
// offset set to knee_offset_rad (0: as shipped).
struct Description {
  fs::path dir, robot_yaml, sim_yaml;
};

Description write_description(const std::string& tag, double knee_offset_rad) {
  Description d;
  d.dir = fs::temp_directory_path() / ("poise_pulse_" + tag + "_" + std::to_string(::getpid()));
  fs::create_directories(d.dir);
  const fs::path src = fs::path(kSource) / "config/robots/tigerbot";
  std::string robot = slurp(src / "tigerbot.yaml");
  robot = std::regex_replace(robot, std::regex("urdf: tigerbot.urdf"),
                             "urdf: " + (src / "tigerbot.urdf").string());
  std::ostringstream off;
  off << "offset_rad: " << knee_offset_rad;
  robot = std::regex_replace(robot, std::regex("(short: [LR]K, .*)offset_rad: 0.0"),
                             "$1" + off.str());
  d.robot_yaml = d.dir / "robot.yaml";
  std::ofstream(d.robot_yaml) << robot;
  std::string sim = slurp(fs::path(kSource) / "config/sim/tigerbot_sim.yaml");
  sim = std::regex_replace(sim, std::regex("robot: \\.\\./robots/tigerbot/tigerbot.yaml"),
                           "robot: " + d.robot_yaml.string());
  d.sim_yaml = d.dir / "sim.yaml";
  std::ofstream(d.sim_yaml) << sim;
  return d;
}

// The SSC-32's channels as the hardware configuration builds them from the description.
hw::Ssc32Config ssc32_from(const Description& d, const model::RobotModel& m) {
  const fs::path hw = d.dir / "hw.yaml";
  std::ofstream(hw) << "servos: {kind: ssc32, device: /dev/ttyUSB0, rate_hz: 50}\n";
  hw::Ssc32Config c = hw::load_hw_robot_config(hw.string(), m).ssc32;
  c.rate_hz = 250;     // a pty has no baud limit: keep the test short
  c.query_every = 0;   // pulses only
  c.reply_timeout_ms = 1000;
  return c;
}

struct Ssc32OnPty {
  explicit Ssc32OnPty(const hw::Ssc32Config& cfg)
      : emu(pty.master()), servo(cfg), link(link_to(pty.slave_path()), servo) {
    link.start();
  }
  static hw::SerialLinkConfig link_to(const std::string& path) {
    hw::SerialLinkConfig lc;
    lc.path = path;
    return lc;
  }
  // Publishes cmd and waits until the emulator has taken a group move made from it: the
  // driver's second move counted after the publish read the mailbox after it (the first may
  // have been under way), and the emulator counts the moves it received in order.
  bool send(const JointCommand& cmd) {
    servo.commands().publish(cmd);
    const uint64_t s0 = servo.stats().moves_sent;
    if (!hw::test::wait_until([&] { return servo.stats().moves_sent >= s0 + 2; })) return false;
    const uint64_t sent = servo.stats().moves_sent;
    return hw::test::wait_until([&] { return emu.moves() >= sent; });
  }
  emu::PtyPair pty;
  emu::Ssc32Emu emu;
  hw::Ssc32 servo;
  hw::SerialLink link;
};

// Every joint from its URDF lower to its upper limit in n steps, all at once (beyond what the
// servo reaches, too: both must saturate alike); a NaN on every joint after each of a few
// steps (each driver must do what it does for NaN, the same).
std::vector<JointCommand> sweep(const model::RobotModel& m, int n) {
  std::vector<JointCommand> seq;
  for (int k = 0; k <= n; ++k) {
    JointCommand c;
    c.n_joints = static_cast<uint16_t>(m.nq());
    for (int j = 0; j < m.nq(); ++j) {
      const model::Joint& J = m.joints[static_cast<size_t>(j)];
      c.q_rad[j] = J.urdf_lower_rad + (J.urdf_upper_rad - J.urdf_lower_rad) * k / n;
    }
    seq.push_back(c);
    if (k % 10 == 5) {
      JointCommand nan = c;
      for (int j = 0; j < m.nq(); ++j) nan.q_rad[j] = std::nan("");
      seq.push_back(nan);
    }
  }
  return seq;
}

void expect_same_pulses(const Description& d) {
  const model::RobotModel m = model::load_robot_model(d.robot_yaml.string());
  sim::SimConfig sc = sim::load_sim_config(d.sim_yaml.string());
  sc.settle_s = 0.0;  // pulses do not depend on the physics
  sim::SimRobot simbot(sc);
  Ssc32OnPty ssc(ssc32_from(d, m));
  // Per joint: commands whose pulses differ, finite and NaN apart, and the first finite one.
  std::vector<int> finite_bad(static_cast<size_t>(m.nq())), nan_bad(static_cast<size_t>(m.nq()));
  std::vector<std::string> first(static_cast<size_t>(m.nq()));
  const std::vector<JointCommand> seq = sweep(m, 40);
  for (size_t k = 0; k < seq.size(); ++k) {
    simbot.write(0, seq[k]);
    ASSERT_TRUE(ssc.send(seq[k])) << "the SSC-32 driver sent no move for command " << k;
    for (int j = 0; j < m.nq(); ++j) {
      const size_t u = static_cast<size_t>(j);
      const int sim_us = static_cast<int>(simbot.joint_pulse_us(j));
      const int ssc_us = ssc.emu.target(m.joints[u].servo_channel);
      const double q = seq[k].q_rad[j];
      // Within the model's joint limits (the ones the output limiter applies) the pulse is the
      // commanded angle, to its 1 us rounding: no driver caps a joint the limits allow.
      if (q >= m.joints[u].lower_rad && q <= m.joints[u].upper_rad) {
        const ServoPulseMap map = m.servo_map(j);
        EXPECT_NEAR(servo_angle_rad(map, ssc_us), q, 0.5 / map.us_per_rad + 1e-12)
            << m.joints[u].name << ": the SSC-32 does not reach an angle within the limits";
      }
      if (sim_us == ssc_us) continue;
      (std::isfinite(q) ? finite_bad : nan_bad)[u]++;
      if (std::isfinite(q) && first[u].empty()) {
        first[u] = "first at q = " + std::to_string(q) + " rad: simulator " +
                   std::to_string(sim_us) + " us, SSC-32 " + std::to_string(ssc_us) + " us";
      }
    }
  }
  for (int j = 0; j < m.nq(); ++j) {
    const size_t u = static_cast<size_t>(j);
    EXPECT_EQ(finite_bad[u], 0) << m.joints[u].name << ": pulses differ over its range; "
                                << first[u];
    EXPECT_EQ(nan_bad[u], 0) << m.joints[u].name << ": pulses differ after a NaN command";
  }
  EXPECT_EQ(ssc.emu.malformed(), 0u);
  // Beyond the reach (the URDF's knee to 2.2 rad) both saturated, and both counted it.
  EXPECT_GT(simbot.pulse_stats().clamped, 0u);
  EXPECT_GT(ssc.servo.stats().clamped, 0u);
  EXPECT_GT(ssc.servo.stats().held, 0u);
}

TEST(ServoPulses, SimulatorAndSsc32AgreeOverEveryJointsRangeAsShipped) {
  const Description d = write_description("shipped", 0.0);
  expect_same_pulses(d);
  fs::remove_all(d.dir);
}

TEST(ServoPulses, SimulatorAndSsc32AgreeOverEveryJointsRangeWithCalibratedKnees) {
  const Description d = write_description("calibrated", 0.6);
  expect_same_pulses(d);
  fs::remove_all(d.dir);
}

}  // namespace
}  // namespace poise
