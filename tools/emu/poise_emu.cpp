// poise-emu: the simulated robot served over pseudo-terminals, as the real robot's boards
// would be: the current-sense board (legacy and framed protocols, with the serial IMU's
// frames; it runs the firmware's own protocol code) and the SSC-32. A controller started with
// `--driver hw` and pointed at the printed device paths runs unchanged against it.
// With --firmware, the board is the firmware image itself, run in simavr's ATmega2560
// (tools/avr_board): the sensing chain's ADC input voltages and the IMU's raw values go into
// the simulated MCU, and what its UART sends is what the host reads.
//
//   poise-emu --config config/tigerbot.yaml [--link-dir DIR] [--duration S] [--push SPEC]...
//             [--seed N] [--frame-period-ms N] [--firmware ELF]
//
// stdout: one line per device, "<name> <path>", then "ready"; the paths stay valid while
// poise-emu runs. With --link-dir, DIR/current_board and DIR/ssc32 are symlinks to them (fixed
// names for a hw YAML). Runs until --duration has passed or SIGINT/SIGTERM.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "drivers/imu/imu_scale.hpp"
#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_config.hpp"
#include "drivers/sim/sim_rng.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/emu/board_emu.hpp"
#include "tools/emu/pty_pair.hpp"
#include "tools/emu/ssc32_emu.hpp"
#ifdef POISE_HAVE_AVR_BOARD
#include "tools/avr_board/avr_board.hpp"
#endif

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

const char* kHelp =
    "usage: poise-emu --config FILE [--link-dir DIR] [--duration S] [--push SPEC]... [--seed N]\n"
    "          [--frame-period-ms N] [--firmware ELF] [--garble SHARE]\n"
    "Serves the simulated robot over pseudo-terminals: current-sense board (legacy and framed,\n"
    "with serial IMU frames) and SSC-32. Prints '<device> <path>' lines, then 'ready'.\n"
    "FILE is poised's configuration (its 'sim:' entry is used) or a simulator YAML.\n"
    "--firmware ELF: the board is that firmware image (build/firmware/poise-current-board.elf)\n"
    "run in simavr's ATmega2560, fed the sensing chain's ADC voltages (its own frame rate;\n"
    "--frame-period-ms does not apply). At the end, stderr has each push's CLOCK_MONOTONIC\n"
    "start time ('push SPEC at monotonic T s').\n"
    "--garble SHARE: flip one byte in that share (0..1) of the board's streamed frames (not\n"
    "with --firmware); at the end, stderr says how many ('garbled N of M board frames').\n";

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
      argc, argv,
      {.valued = {"--config", "--link-dir", "--duration", "--push", "--seed", "--frame-period-ms",
                  "--firmware", "--garble"}});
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
  std::unique_ptr<poise::emu::BoardEmu> board;
#ifdef POISE_HAVE_AVR_BOARD
  std::unique_ptr<poise::avr::AvrBoard> avr_board;
#endif
  if (args.has("--firmware")) {
#ifdef POISE_HAVE_AVR_BOARD
    poise::avr::AvrBoardConfig bc;
    bc.elf = args.str("--firmware", "");
    if (!std::filesystem::exists(bc.elf)) {
      throw poise::ConfigError("command line", "--firmware", "'" + bc.elf + "': no such file");
    }
    bc.pty_master_fd = board_pty.master();
    avr_board = std::make_unique<poise::avr::AvrBoard>(bc);
#else
    throw poise::ConfigError("command line", "--firmware",
                             "this build has no AVR simulator (libsimavr-dev, gcc-avr)");
#endif
  } else {
    board = std::make_unique<poise::emu::BoardEmu>(board_pty.master(),
                                                   static_cast<uint8_t>(robot.n_channels()),
                                                   static_cast<uint16_t>(frame_ms),
                                                   /*with_imu=*/true);
    board->set_garble(args.real("--garble", 0.0, 0.0, 1.0), cfg.seed);
  }
  if (args.has("--garble") && !board) {
    throw poise::ConfigError("command line", "--garble", "not with --firmware");
  }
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
  // The firmware image's ADC sees the RC filter's voltage plus the converter's input noise
  // (the sensing chain's adc_noise_V), drawn afresh every millisecond.
  poise::sim::SimRng adc_noise(cfg.seed ^ 0xad0c0de5ull);
  const double adc_noise_V = cfg.chain.adc_noise_V;
  std::vector<int64_t> push_start_ns(robot.push_log().size(), 0);
  const double gyro_lsb = poise::hw::itg3200_radps(1);
  const double accel_lsb = poise::hw::adxl345_mps2(1);
  const int64_t step_ns = 1'000'000;  // serve at 1 kHz, the board's own tick
  const int64_t t0 = now_ns();
#ifdef POISE_HAVE_AVR_BOARD
  if (avr_board) avr_board->start();
#endif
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
    // A push's start on the wall clock: the simulator's time origin is the first read (loop
    // time step_ns), and loop time k·step_ns is served at t0 + k·step_ns.
    for (std::size_t i = 0; i < push_start_ns.size(); ++i) {
      const poise::sim::PushRecord& p = robot.push_log()[i];
      if (push_start_ns[i] == 0 && p.applied) {
        push_start_ns[i] = t0 + step_ns + static_cast<int64_t>(std::llround(p.t_s * 1e9));
      }
    }
    const std::array<int16_t, 6> imu_raw = {
        to_raw(frame.imu.gyro_radps[0], gyro_lsb),  to_raw(frame.imu.gyro_radps[1], gyro_lsb),
        to_raw(frame.imu.gyro_radps[2], gyro_lsb),  to_raw(frame.imu.accel_mps2[0], accel_lsb),
        to_raw(frame.imu.accel_mps2[1], accel_lsb), to_raw(frame.imu.accel_mps2[2], accel_lsb)};
    if (board) {
      for (int c = 0; c < robot.n_channels(); ++c) counts[c] = frame.current.counts[c];
      board->set_counts(counts);
      board->set_imu_raw(imu_raw);
    }
#ifdef POISE_HAVE_AVR_BOARD
    if (avr_board) {
      for (int c = 0; c < robot.n_channels(); ++c) {
        avr_board->set_input_V(c, robot.adc_input_V(c) + adc_noise_V * adc_noise.gaussian());
      }
      avr_board->set_imu_raw(imu_raw);
    }
#endif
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
  for (std::size_t i = 0; i < push_start_ns.size(); ++i) {
    if (push_start_ns[i] == 0) continue;
    std::fprintf(stderr, "poise-emu: push %s at monotonic %.6f s\n",
                 robot.push_log()[i].spec.c_str(), static_cast<double>(push_start_ns[i]) * 1e-9);
  }
#ifdef POISE_HAVE_AVR_BOARD
  if (avr_board) {
    avr_board->stop();
    const poise::avr::AvrBoardStats s = avr_board->stats();
    std::fprintf(stderr,
                 "poise-emu: firmware image ran %.3f s simulated, %llu bytes sent, %llu "
                 "received, %llu resets, worst real-time lag %.1f ms%s\n",
                 static_cast<double>(s.cycles) / 16e6, static_cast<unsigned long long>(s.tx_bytes),
                 static_cast<unsigned long long>(s.rx_bytes),
                 static_cast<unsigned long long>(s.resets),
                 static_cast<double>(s.realtime_lag_ns) * 1e-6, s.crashed ? ", core stopped" : "");
  }
#endif
  if (board && board->frames_garbled() > 0) {
    std::fprintf(stderr, "poise-emu: garbled %llu of %llu board frames\n",
                 static_cast<unsigned long long>(board->frames_garbled()),
                 static_cast<unsigned long long>(board->frames_sent()));
  }
  const auto& truth = robot.ground_truth();
  std::fprintf(stderr, "poise-emu: %.2f s simulated, max tilt %.1f deg, %s, %.3f s slip\n",
               truth.t_s, truth.max_tilt_deg, truth.fallen ? "fallen" : "standing",
               robot.realtime_slip_s());
  return poise::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return poise::run_program("poise-emu", run, argc, argv); }
