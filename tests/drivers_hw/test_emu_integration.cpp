// Integration: the real poise-emu process (the simulated TigerBot served over pseudo-
// terminals) and HwRobot pointed at the device paths it prints — the same path `poised
// --driver hw` takes. Proves the drivers, the firmware protocol code and the simulator agree:
// fresh current counts and IMU readings arrive in both board protocols, and commands sent
// through the SSC-32 keep the simulated robot standing.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "drivers/hw/hw_robot.hpp"
#include "drivers/hw/hw_robot_config.hpp"
#include "drivers/firmware/frame_format.hpp"
#include "drivers/serial/monotonic_clock.hpp"
#include "estimators/model/robot_model.hpp"
#include "yaml-cpp/yaml.h"

extern char** environ;

namespace poise::hw {
namespace {

// poise-emu as a child process; its stdout lines "<device> <path>" up to "ready".
class EmuProcess {
 public:
  // firmware: the board's image for --firmware (the board in simavr); empty: the protocol
  // code's emulator.
  // extra: more flags (a --duration there replaces the default 60 s).
  explicit EmuProcess(const std::string& firmware = "", const std::vector<std::string>& extra = {}) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    const std::string config = std::string(POISE_SOURCE_DIR) + "/config/tigerbot.yaml";
    std::vector<char*> argv = {const_cast<char*>(POISE_EMU_BIN), const_cast<char*>("--config"),
                               const_cast<char*>(config.c_str())};
    if (std::find(extra.begin(), extra.end(), "--duration") == extra.end()) {
      argv.push_back(const_cast<char*>("--duration"));
      argv.push_back(const_cast<char*>("60"));
    }
    for (const std::string& a : extra) argv.push_back(const_cast<char*>(a.c_str()));
    if (!firmware.empty()) {
      argv.push_back(const_cast<char*>("--firmware"));
      argv.push_back(const_cast<char*>(firmware.c_str()));
    }
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, POISE_EMU_BIN, &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    out_ = fdopen(fds[0], "r");
    char line[256];
    while (pid_ > 0 && out_ && std::fgets(line, sizeof line, out_)) {
      std::string s(line);
      if (!s.empty() && s.back() == '\n') s.pop_back();
      if (s == "ready") {
        ready_ = true;
        break;
      }
      const auto sp = s.find(' ');
      if (sp != std::string::npos) paths_[s.substr(0, sp)] = s.substr(sp + 1);
    }
  }
  ~EmuProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      // SIGKILL if it did not stop: a test that failed on a stuck emulator still ends.
      if (wait_exit(std::chrono::seconds(10)) == -1 && pid_ > 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
      }
    }
    if (out_) std::fclose(out_);
  }
  bool ready() const { return ready_; }
  // Waits up to timeout for the process to end; its exit status, or -1 if it still runs.
  int wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (pid_ > 0) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      if (std::chrono::steady_clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  void signal(int sig) const {
    if (pid_ > 0) kill(pid_, sig);
  }
  std::string path(const std::string& device) const {
    const auto it = paths_.find(device);
    return it == paths_.end() ? "" : it->second;
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  bool ready_ = false;
  std::map<std::string, std::string> paths_;
};

HwRobotConfig emu_config(const EmuProcess& emu, BoardProtocolKind protocol) {
  // The hw YAML a user would write, with the SSC-32 calibration from the robot description.
  static const model::RobotModel robot = model::load_robot_model(
      std::string(POISE_SOURCE_DIR) + "/config/robots/tigerbot/tigerbot.yaml");
  const std::string proto = protocol == BoardProtocolKind::kLegacy ? "legacy" : "framed";
  const std::string imu = protocol == BoardProtocolKind::kLegacy ? "none" : "serial";
  const YAML::Node node =
      YAML::Load(std::string("current_board: {device: ") + emu.path("current_board") +
                 ", protocol: " + proto + ", channels: 11, poll_hz: 100, max_age_ms: 50}\n" +
                 "imu: {source: " + imu + ", max_age_ms: 50}\n" +
                 "servos: {kind: ssc32, device: " + emu.path("ssc32") + ", rate_hz: 50}\n");
  return parse_hw_robot_config(node, "emu_integration_test", robot);
}

// Runs a 200 Hz loop for seconds, commanding the standing pose; returns fresh-cycle counts.
struct LoopResult {
  int cycles = 0, fresh_current = 0, fresh_imu = 0, device_lost = 0;
  uint32_t counts_sum = 0;
  double accel_z = 0.0, accel_norm = 0.0;
};

LoopResult run_loop(HwRobot& robot, double seconds) {
  const std::vector<double> standing = {0, 0, -0.25, 0.5, -0.25, 0, 0, 0, -0.25, 0.5, -0.25, 0, 0};
  JointCommand cmd;
  cmd.n_joints = 13;
  for (int j = 0; j < 13; ++j) cmd.q_rad[j] = standing[j];
  LoopResult r;
  const int64_t t_end = monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
  SensorFrame f;
  while (monotonic_ns() < t_end) {
    const int64_t t = monotonic_ns();
    robot.read(t, f);
    robot.write(t, cmd);
    ++r.cycles;
    if (f.current.flags == 0) {
      ++r.fresh_current;
      r.counts_sum = 0;
      for (int c = 0; c < 11; ++c) r.counts_sum += f.current.counts[c];
    }
    if (f.imu.flags == 0) {
      ++r.fresh_imu;
      r.accel_z = f.imu.accel_mps2[2];
      r.accel_norm = std::hypot(f.imu.accel_mps2[0], f.imu.accel_mps2[1], f.imu.accel_mps2[2]);
    }
    if (f.fault & kDriverFaultDeviceLost) ++r.device_lost;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return r;
}

TEST(EmuIntegration, framed_board_serial_imu_and_ssc32_against_the_simulated_robot) {
  EmuProcess emu;
  ASSERT_TRUE(emu.ready());
  HwRobot robot(emu_config(emu, BoardProtocolKind::kFramed));
  robot.activate();
  const LoopResult r = run_loop(robot, 2.0);
  robot.deactivate();
  EXPECT_GT(r.fresh_current, r.cycles / 2);
  EXPECT_GT(r.fresh_imu, r.cycles / 2);
  EXPECT_GT(r.counts_sum, 0u);          // standing servos draw current
  EXPECT_NEAR(r.accel_norm, 9.8, 0.8);  // at rest: the IMU feels gravity only
  EXPECT_GT(r.accel_z, 8.5);            // and the robot is still upright
  EXPECT_EQ(r.device_lost, 0);
  const CurrentBoardStats s = robot.current_board()->stats();
  EXPECT_EQ(s.crc_errors + s.garbage_bytes + s.bad_header, 0u);
  EXPECT_GT(robot.ssc32()->stats().moves_sent, 50u);
  EXPECT_GT(robot.ssc32()->stats().replies_ok, 1u);  // QP read-back from the emulated SSC-32
  EXPECT_EQ(robot.ssc32()->stats().clamped, 0u);
}

#ifdef POISE_FIRMWARE_ELF
// The same, with the board's real firmware image in simavr between the simulated robot's
// sensing chain and the driver.
TEST(EmuIntegration, framed_board_through_the_firmware_image_against_the_simulated_robot) {
  EmuProcess emu(POISE_FIRMWARE_ELF);
  ASSERT_TRUE(emu.ready());
  HwRobot robot(emu_config(emu, BoardProtocolKind::kFramed));
  robot.activate();
  const LoopResult r = run_loop(robot, 2.0);
  robot.deactivate();
  EXPECT_GT(r.fresh_current, r.cycles / 2);
  EXPECT_GT(r.fresh_imu, r.cycles / 2);
  EXPECT_GT(r.counts_sum, 0u);
  EXPECT_NEAR(r.accel_norm, 9.8, 0.8);
  EXPECT_GT(r.accel_z, 8.5);
  EXPECT_EQ(r.device_lost, 0);
  const CurrentBoardStats s = robot.current_board()->stats();
  EXPECT_EQ(s.crc_errors + s.garbage_bytes + s.bad_header, 0u);
  EXPECT_GT(s.samples, 100u);  // 100 Hz frames from the image
  EXPECT_GT(s.imu_samples, 100u);
  EXPECT_GT(robot.ssc32()->stats().moves_sent, 50u);
}
#endif

TEST(EmuIntegration, legacy_board_protocol_against_the_simulated_robot) {
  EmuProcess emu;
  ASSERT_TRUE(emu.ready());
  HwRobot robot(emu_config(emu, BoardProtocolKind::kLegacy));
  robot.activate();
  const LoopResult r = run_loop(robot, 1.5);
  robot.deactivate();
  EXPECT_GT(r.fresh_current, r.cycles / 2);
  EXPECT_GT(r.counts_sum, 0u);
  const CurrentBoardStats s = robot.current_board()->stats();
  EXPECT_GT(s.samples, 50u);
  EXPECT_EQ(s.bad_digit + s.overlong + s.out_of_range, 0u);
}

}  // namespace
}  // namespace poise::hw

namespace poise::hw {
namespace {

// A client that started the board streaming and went away: the board's frames (every 1 ms
// here) fill the pty's buffer within seconds, as nobody reads them. poise-emu still ends at
// its --duration, and at SIGTERM, instead of stalling on the full line.
void start_streaming_and_leave(const EmuProcess& emu) {
  const int fd = ::open(emu.path("current_board").c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  const uint8_t start = fw::kCmdStartFramed;
  ASSERT_EQ(::write(fd, &start, 1), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::close(fd);
}

TEST(EmuIntegration, ends_at_its_duration_after_its_client_has_gone) {
  EmuProcess emu("", {"--frame-period-ms", "1", "--duration", "8"});
  ASSERT_TRUE(emu.ready());
  start_streaming_and_leave(emu);
  // 8 s of serving, then the end; generous for a loaded machine, far below "never".
  EXPECT_EQ(emu.wait_exit(std::chrono::seconds(30)), 0);
}

TEST(EmuIntegration, ends_at_sigterm_after_its_client_has_gone) {
  EmuProcess emu("", {"--frame-period-ms", "1"});
  ASSERT_TRUE(emu.ready());
  start_streaming_and_leave(emu);
  std::this_thread::sleep_for(std::chrono::seconds(8));  // the line is full by now
  ASSERT_EQ(emu.wait_exit(std::chrono::milliseconds(0)), -1) << "ended before its 60 s";
  emu.signal(SIGTERM);
  EXPECT_EQ(emu.wait_exit(std::chrono::seconds(5)), 0);
}

}  // namespace
}  // namespace poise::hw
