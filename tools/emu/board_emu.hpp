#pragma once
// The current-sense board, emulated on a pty master: it runs the firmware's own
// fw::BoardProtocol (the code the AVR runs) on a 1 ms tick, so the host driver is tested
// against the real protocol logic. Tests can also make it silent and inject raw bytes
// (garbage, corrupted or truncated frames) to exercise every error path.

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "drivers/firmware/board_protocol.hpp"

namespace poise::emu {

class BoardEmu {
 public:
  BoardEmu(int master_fd, uint8_t n_channels, uint16_t frame_period_ms, bool with_imu = false)
      : fd_(master_fd), n_(n_channels), proto_(n_channels, frame_period_ms), imu_(with_imu) {
    // A board's UART sends whether or not anyone listens: once the host has gone and the
    // pty's buffer is full, bytes are dropped (write_all) instead of blocking this thread
    // while it holds mu_, which would stall every caller of set_counts (poise-emu's loop,
    // and with it --duration and SIGTERM).
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
    for (uint8_t i = 0; i < n_; ++i) counts_[i] = static_cast<uint16_t>(100 + 37 * i);
    thread_ = std::thread([this] { run(); });
  }
  ~BoardEmu() { stop(); }

  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  void set_counts(const std::vector<uint16_t>& c) {
    std::lock_guard<std::mutex> l(mu_);
    for (std::size_t i = 0; i < c.size() && i < counts_.size(); ++i) counts_[i] = c[i];
  }
  void set_imu_raw(const std::array<int16_t, 6>& raw) {
    std::lock_guard<std::mutex> l(mu_);
    imu_raw_ = raw;
  }
  // Silent: reads and drops host bytes, sends nothing (a board that hung).
  void set_silent(bool s) { silent_.store(s); }
  void send_raw(const std::vector<uint8_t>& bytes) {
    std::lock_guard<std::mutex> l(mu_);
    write_all(bytes.data(), bytes.size());
  }
  // Garbles a share of the streamed frames: one byte of each chosen one is flipped (the
  // host's parser then rejects it by CRC or header, or loses sync for a while). Deterministic
  // for a seed.
  void set_garble(double share, uint64_t seed) {
    std::lock_guard<std::mutex> l(mu_);
    garble_share_ = share;
    rng_ = seed * 0x9e3779b97f4a7c15ull + 1;
  }
  uint64_t frames_sent() const { return frames_.load(); }
  uint64_t frames_garbled() const { return garbled_.load(); }
  uint64_t host_bytes() const { return host_bytes_.load(); }
  uint64_t polls_seen() const { return polls_.load(); }

 private:
  void write_all(const uint8_t* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w <= 0) return;  // the master closed, or the line is full (EAGAIN): drop the rest
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  void run() {
    const auto t0 = std::chrono::steady_clock::now();
    std::array<uint8_t, 64> in{};
    std::array<uint8_t, 128> out{};
    while (!stop_.load()) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 1) > 0 && (p.revents & POLLIN)) {
        const ssize_t r = ::read(fd_, in.data(), in.size());
        for (ssize_t i = 0; i < r; ++i) {
          host_bytes_.fetch_add(1);
          if (in[i] == fw::kCmdLegacyPoll) polls_.fetch_add(1);
          if (silent_.load()) continue;
          std::lock_guard<std::mutex> l(mu_);
          const uint8_t len = proto_.on_host_byte(in[i], counts_.data(), out.data());
          write_all(out.data(), len);
        }
      }
      if (silent_.load()) continue;
      const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::steady_clock::now() - t0)
                          .count();
      std::lock_guard<std::mutex> l(mu_);
      const uint8_t len = proto_.on_tick(static_cast<uint16_t>(ms), counts_.data(),
                                         imu_ ? imu_raw_.data() : nullptr, out.data());
      if (len > 0) {
        frames_.fetch_add(1);
        if (garble_share_ > 0 && uniform() < garble_share_) {
          out[static_cast<std::size_t>(uniform() * len)] ^= 0x5a;
          garbled_.fetch_add(1);
        }
      }
      write_all(out.data(), len);
    }
  }

  double uniform() {  // xorshift64*, [0, 1)
    rng_ ^= rng_ >> 12;
    rng_ ^= rng_ << 25;
    rng_ ^= rng_ >> 27;
    return static_cast<double>((rng_ * 0x2545f4914f6cdd1dull) >> 11) * 0x1.0p-53;
  }

  int fd_;
  uint8_t n_;
  fw::BoardProtocol proto_;
  bool imu_;
  std::array<uint16_t, 16> counts_{};
  std::array<int16_t, 6> imu_raw_{};
  std::mutex mu_;
  std::atomic<bool> stop_{false}, silent_{false};
  std::atomic<uint64_t> host_bytes_{0}, polls_{0}, frames_{0}, garbled_{0};
  double garble_share_ = 0;  // guarded by mu_
  uint64_t rng_ = 1;
  std::thread thread_;
};

}  // namespace poise::emu
