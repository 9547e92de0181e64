// poise-emu: the simulated robot served over pseudo-terminals, as the real robot's boards
// would be: the current-sense board (legacy and framed protocols, with the serial IMU's
// frames; it runs the firmware's own protocol code) and the SSC-32. A controller started with
// `--driver hw` and pointed at the printed device paths runs unchanged against it.
//
//   poise-emu --config config/tigerbot.yaml [--link-dir DIR] [--duration S] [--push SPEC]...
//             [--seed N] [--frame-period-ms N]
//
// stdout: one line per device, "<name> <path>", then "ready"; the paths stay valid while
// poise-emu runs. With --link-dir, DIR/current_board and DIR/ssc32 are symlinks to them (fixed
// names for a hw YAML). Runs until --duration has passed or SIGINT/SIGTERM.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "drivers/imu/imu_scale.hpp"
#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_config.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/emu/board_emu.hpp"
#include "tools/emu/pty_pair.hpp"
#include "tools/emu/ssc32_emu.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

const char* kHelp =
    "poise-emu --config FILE [--link-dir DIR] [--duration S] [--push SPEC]... [--seed N]\n"
    "          [--frame-period-ms N]\n"
    "Serves the simulated robot over pseudo-terminals: current-sense board (legacy and framed,\n"
    "with serial IMU frames) and SSC-32. Prints '<device> <path>' lines, then 'ready'.\n"
    "FILE is poised's configuration (its 'sim:' entry is used) or a simulator YAML.\n";

// poised's configuration names the simulator YAML under `sim:`; a simulator YAML itself has
// `robot:` and `physics:`.
std::string sim_yaml_path(const std::string& config) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(config);
  } catch (const YAML::Exception& e) {
    throw poise::ConfigError(config, "", std::string("cannot read: ") + e.what());
  }
  if (root.IsMap() && root["sim"] && root["sim"].IsScalar()) {
    std::filesystem::path p = root["sim"].as<std::string>();
    if (p.is_relative()) p = std::filesystem::path(config).parent_path() / p;
    return p.string();
  }
  return config;
}

int16_t to_raw(double v, double lsb) {
  const double r = std::round(v / lsb);
  return static_cast<int16_t>(std::clamp(r, -32768.0, 32767.0));
}

void sleep_until(int64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

int run(int argc, char** argv) {
  poise::CliArgs args(
      argc, argv, {"--config", "--link-dir", "--duration", "--push", "--seed", "--frame-period-ms"},
      {});
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return poise::kExitOk;
  }
  const std::string config = args.required("--config");
  const double duration_s = args.real("--duration", 0.0, 0.0, 1e6);
  const int frame_ms = static_cast<int>(args.integer("--frame-period-ms", 10, 1, 1000));
  poise::sim::SimConfig cfg = poise::sim::load_sim_config(sim_yaml_path(config));
  cfg.mode = poise::sim::SimMode::kRealTime;  // served in wall-clock time
  if (args.has("--seed")) {
    cfg.seed = static_cast<uint64_t>(args.integer("--seed", 1, 0, INT64_MAX));
  }
  std::vector<poise::sim::PushSpec> pushes;
  for (const std::string& p : args.all("--push")) {
    pushes.push_back(poise::sim::parse_push_spec(p));
    if (duration_s > 0) poise::sim::check_push_in_run(pushes.back(), duration_s);
  }

  poise::sim::SimRobot robot(cfg);
  for (const auto& p : pushes) robot.schedule_push(p);
  const poise::sim::RobotYaml& ry = cfg.robot;

  poise::emu::PtyPair board_pty, servo_pty;
  poise::emu::BoardEmu board(board_pty.master(), static_cast<uint8_t>(robot.n_channels()),
                             static_cast<uint16_t>(frame_ms), /*with_imu=*/true);
  poise::emu::Ssc32Emu ssc32(servo_pty.master());

  std::vector<std::pair<std::string, std::string>> devices = {
      {"current_board", board_pty.slave_path()}, {"ssc32", servo_pty.slave_path()}};
  if (args.has("--link-dir")) {
    const std::filesystem::path dir = args.str("--link-dir", "");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    for (auto& [name, path] : devices) {
      const auto link = dir / name;
      std::filesystem::remove(link, ec);
      std::filesystem::create_symlink(path, link, ec);
      if (ec) throw poise::ConfigError("command line", "--link-dir", ec.message());
    }
  }
  for (const auto& [name, path] : devices) std::printf("%s %s\n", name.c_str(), path.c_str());
  std::printf("ready\n");
  std::fflush(stdout);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const double gyro_lsb = poise::hw::itg3200_radps(1);
  const double accel_lsb = poise::hw::adxl345_mps2(1);
  const int64_t step_ns = 1'000'000;  // serve at 1 kHz, the board's own tick
  const int64_t t0 = now_ns();
  poise::SensorFrame frame;
  poise::JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(robot.n_joints());
  for (int j = 0; j < robot.n_joints(); ++j) cmd.q_rad[j] = robot.standing_q_rad()[j];
  std::vector<uint16_t> counts(robot.n_channels());
  for (int64_t k = 1; !g_stop.load(); ++k) {
    const int64_t t = k * step_ns;
    if (duration_s > 0 && t > static_cast<int64_t>(duration_s * 1e9)) break;
    sleep_until(t0 + t);
    robot.read(t, frame);
    for (int c = 0; c < robot.n_channels(); ++c) counts[c] = frame.current.counts[c];
    board.set_counts(counts);
    board.set_imu_raw(
        {to_raw(frame.imu.gyro_radps[0], gyro_lsb), to_raw(frame.imu.gyro_radps[1], gyro_lsb),
         to_raw(frame.imu.gyro_radps[2], gyro_lsb), to_raw(frame.imu.accel_mps2[0], accel_lsb),
         to_raw(frame.imu.accel_mps2[1], accel_lsb), to_raw(frame.imu.accel_mps2[2], accel_lsb)});
    // The SSC-32's present pulses back to joint angles (the robot YAML's calibration);
    // a channel never commanded keeps the standing pose.
    for (int j = 0; j < robot.n_joints(); ++j) {
      const auto& jy = ry.joints[j];
      const int pw = ssc32.pulse(jy.servo_channel);
      if (pw > 0) cmd.q_rad[j] = servo_angle_rad(jy.pulse, pw);
    }
    cmd.t_ns = t;
    robot.write(t, cmd);
    if (robot.fault().active) {
      std::fprintf(stderr, "poise-emu: simulation fault at %.3f s: %s\n", robot.fault().t_s,
                   robot.fault().where.data());
      return poise::kExitRuntime;
    }
  }
  const auto& truth = robot.ground_truth();
  std::fprintf(stderr, "poise-emu: %.2f s simulated, max tilt %.1f deg, %s, %.3f s slip\n",
               truth.t_s, truth.max_tilt_deg, truth.fallen ? "fallen" : "standing",
               robot.realtime_slip_s());
  return poise::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const poise::ConfigError& e) {
    std::fprintf(stderr, "poise-emu: %s\n", e.what());
    return poise::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "poise-emu: %s\n", e.what());
    return poise::kExitRuntime;
  }
}
