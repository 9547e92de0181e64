// poise-avr-timing: the firmware image's frame rate and jitter, in simavr at real time, as the
// host sees it. The image runs on its own thread (AvrBoard::start) behind a pseudo-terminal;
// this program opens the slave as the driver would (raw 115200), sends 'F' and stamps each
// current frame's arrival (CLOCK_MONOTONIC right after read()). Prints one JSON object:
// inter-frame times on the host's clock and on the board's (simulated) clock, p50/p99/max.
//
//   poise-avr-timing --firmware build/firmware/poise-current-board.elf [--seconds S]

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "drivers/current_board/framed_parser.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/avr_board/avr_board.hpp"
#include "tools/emu/pty_pair.hpp"

namespace {

const char* kHelp =
    "poise-avr-timing --firmware ELF [--seconds S]\n"
    "Runs the board's firmware image in simavr at real time behind a pty, streams framed\n"
    "frames for S seconds (default 10) and prints their inter-frame times as JSON: on the\n"
    "host's clock (arrival after read()) and on the board's simulated clock.\n";

int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0, mean = 0;
  std::size_t n = 0;
};

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.n = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  p.max = v.back();
  for (double x : v) p.mean += x;
  p.mean /= static_cast<double>(v.size());
  return p;
}

// Stamps the arrival of every current frame the parser accepts.
struct Stamper : poise::hw::FramedSink {
  int64_t t_rx_ns = 0;
  std::vector<int64_t> arrivals;
  void on_currents(const poise::CurrentCounts&) override { arrivals.push_back(t_rx_ns); }
  void on_imu(const poise::hw::RawImuFrame&) override {}
};

std::string json(const char* name, const Percentiles& p) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "\"%s\": {\"n\": %zu, \"mean_ms\": %.4f, \"p50_ms\": %.4f, \"p99_ms\": %.4f, "
                "\"max_ms\": %.4f}",
                name, p.n, p.mean, p.p50, p.p99, p.max);
  return buf;
}

int run(int argc, char** argv) {
  const poise::CliArgs args(argc, argv, {.valued = {"--firmware", "--seconds"}});
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return poise::kExitOk;
  }
  const std::string elf = args.required("--firmware");
  if (!std::filesystem::exists(elf)) {
    throw poise::ConfigError("command line", "--firmware", "'" + elf + "': no such file");
  }
  const double seconds = args.real("--seconds", 10.0, 0.5, 3600.0);

  poise::emu::PtyPair pty;
  poise::avr::AvrBoardConfig cfg;
  cfg.elf = elf;
  cfg.pty_master_fd = pty.master();
  cfg.log_tx = true;
  poise::avr::AvrBoard board(cfg);
  for (int c = 0; c < 11; ++c) board.set_input_V(c, 0.5 + 0.3 * c);

  const int fd = ::open(pty.slave_path().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) throw std::runtime_error("cannot open " + pty.slave_path());
  termios t{};
  tcgetattr(fd, &t);
  cfmakeraw(&t);
  cfsetspeed(&t, B115200);
  tcsetattr(fd, TCSANOW, &t);

  board.start();
  const int64_t t_boot = mono_ns() + 50'000'000;  // let it boot and sweep
  while (mono_ns() < t_boot) ::usleep(1000);
  const uint8_t start = 'F';
  if (::write(fd, &start, 1) != 1) throw std::runtime_error("cannot write to the board");
  const uint64_t sim_start = board.sim_ns();

  poise::hw::FramedParser parser(11);
  Stamper stamps;
  const int64_t t_end = mono_ns() + static_cast<int64_t>(seconds * 1e9);
  uint8_t buf[512];
  while (mono_ns() < t_end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 10) <= 0) continue;
    const ssize_t r = ::read(fd, buf, sizeof buf);
    stamps.t_rx_ns = mono_ns();
    for (ssize_t i = 0; i < r; ++i) parser.push(buf[i], stamps);
  }
  board.stop();
  ::close(fd);

  std::vector<double> host_ms, board_ms;
  for (std::size_t i = 1; i < stamps.arrivals.size(); ++i) {
    host_ms.push_back(static_cast<double>(stamps.arrivals[i] - stamps.arrivals[i - 1]) * 1e-6);
  }
  const std::vector<poise::avr::TxByte> log = board.tx_log();
  uint64_t last = 0;
  for (std::size_t i = 0; i + 2 < log.size(); ++i) {
    if (log[i].t_ns < sim_start || log[i].byte != 0xA5 || log[i + 1].byte != 0x5A ||
        log[i + 2].byte != 0x01) {
      continue;
    }
    if (last != 0) board_ms.push_back(static_cast<double>(log[i].t_ns - last) * 1e-6);
    last = log[i].t_ns;
  }
  const poise::avr::AvrBoardStats s = board.stats();
  const poise::hw::FramedParserStats& ps = parser.stats();
  const double rate_hz = host_ms.empty() ? 0.0 : 1e3 / percentiles(host_ms).mean;
  std::printf(
      "{\"seconds\": %.1f, \"frames\": %zu, \"rate_hz\": %.3f, %s, %s, \"crc_errors\": %llu, "
      "\"seq_gaps\": %llu, \"realtime_lag_max_ms\": %.2f, \"resets\": %llu}\n",
      seconds, stamps.arrivals.size(), rate_hz, json("host_interframe", percentiles(host_ms)).c_str(),
      json("board_interframe", percentiles(board_ms)).c_str(),
      static_cast<unsigned long long>(ps.crc_errors), static_cast<unsigned long long>(ps.seq_gaps),
      static_cast<double>(s.realtime_lag_ns) * 1e-6, static_cast<unsigned long long>(s.resets));
  return poise::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return poise::run_program("poise-avr-timing", run, argc, argv); }
