#pragma once
// An SSC-32 on a pty master: parses group moves ("#<ch>P<pw>...T<ms>\r") and, as the real
// board does, moves every listed channel linearly from where it is to its target so that all
// arrive together after T ms (a channel's first pulse ever is output at once). Answers
// "QP <ch> ..." with one byte per channel, the present pulse / 10. Malformed commands are
// counted and ignored, as the real board ignores them.

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cctype>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace poise::emu {

class Ssc32Emu {
 public:
  explicit Ssc32Emu(int master_fd) : fd_(master_fd) {
    // A reply nobody reads is dropped once the pty's buffer is full, as a UART's would be,
    // rather than blocking this thread inside handle() with mu_ held (which would stall
    // pulse(), and so poise-emu's loop).
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
    pulse_.fill(0);
    thread_ = std::thread([this] { run(); });
  }
  ~Ssc32Emu() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  void set_silent(bool s) { silent_.store(s); }
  // Answers QP with the present pulse plus this (a controller whose outputs differ from what
  // it was told: reset, a lost command, a servo on another channel).
  void set_readback_offset_us(int us) { readback_offset_us_.store(us); }
  // The pulse being output now (0: never set).
  int pulse(int ch) {
    std::lock_guard<std::mutex> l(mu_);
    return present(ch, Clock::now());
  }
  int target(int ch) {
    std::lock_guard<std::mutex> l(mu_);
    return pulse_[ch];
  }
  int last_time_ms() {
    std::lock_guard<std::mutex> l(mu_);
    return time_ms_;
  }
  std::string last_command() {
    std::lock_guard<std::mutex> l(mu_);
    return last_;
  }
  uint64_t moves() const { return moves_.load(); }
  uint64_t queries() const { return queries_.load(); }
  uint64_t malformed() const { return malformed_.load(); }

 private:
  void run() {
    std::string line;
    char buf[256];
    while (!stop_.load()) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 2) <= 0 || !(p.revents & POLLIN)) continue;
      const ssize_t r = ::read(fd_, buf, sizeof buf);
      for (ssize_t i = 0; i < r; ++i) {
        if (buf[i] != '\r') {
          line.push_back(buf[i]);
          continue;
        }
        handle(line);
        line.clear();
      }
    }
  }
  static bool number(const std::string& s, std::size_t& k, int& v) {
    while (k < s.size() && s[k] == ' ') ++k;
    if (k >= s.size() || !std::isdigit(static_cast<unsigned char>(s[k]))) return false;
    v = 0;
    while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])))
      v = v * 10 + (s[k++] - '0');
    return true;
  }
  void handle(const std::string& s) {
    std::lock_guard<std::mutex> l(mu_);
    last_ = s;
    if (s.rfind("QP", 0) == 0) {
      std::vector<uint8_t> reply;
      std::size_t k = 0;
      while (k < s.size()) {
        while (k < s.size() && s[k] == ' ') ++k;
        if (k >= s.size()) break;
        int ch = 0;
        if (s.compare(k, 2, "QP") != 0 || !number(s, k += 2, ch) || ch > 31) {
          malformed_.fetch_add(1);
          return;
        }
        reply.push_back(
            static_cast<uint8_t>((present(ch, Clock::now()) + readback_offset_us_.load()) / 10));
      }
      queries_.fetch_add(1);
      if (!silent_.load()) (void)!::write(fd_, reply.data(), reply.size());
      return;
    }
    std::array<int, 32> next = pulse_;
    std::size_t k = 0;
    int t = 0;
    while (k < s.size()) {
      int ch = 0, pw = 0;
      if (s[k] == '#') {
        ++k;
        if (!number(s, k, ch) || ch > 31 || k >= s.size() || s[k++] != 'P' || !number(s, k, pw) ||
            pw < 500 || pw > 2500) {
          malformed_.fetch_add(1);
          return;
        }
        next[ch] = pw;
      } else if (s[k] == 'T') {
        ++k;
        if (!number(s, k, t)) {
          malformed_.fetch_add(1);
          return;
        }
      } else {
        malformed_.fetch_add(1);
        return;
      }
    }
    const auto now = Clock::now();
    // Every channel, listed or not, goes on from where it is now.
    for (int ch = 0; ch < 32; ++ch) start_[ch] = pulse_[ch] == 0 ? next[ch] : present(ch, now);
    t_start_ = now;
    duration_ = std::chrono::milliseconds(t);
    pulse_ = next;
    time_ms_ = t;
    moves_.fetch_add(1);
  }
  using Clock = std::chrono::steady_clock;
  // Caller holds mu_.
  int present(int ch, Clock::time_point now) const {
    if (duration_.count() <= 0 || now >= t_start_ + duration_) return pulse_[ch];
    const double f = std::chrono::duration<double>(now - t_start_).count() /
                     std::chrono::duration<double>(duration_).count();
    return static_cast<int>(start_[ch] + f * (pulse_[ch] - start_[ch]) + 0.5);
  }

  int fd_;
  std::array<int, 32> pulse_{};  // targets
  std::array<int, 32> start_{};  // where the current move started
  Clock::time_point t_start_{};
  Clock::duration duration_{};
  int time_ms_ = 0;
  std::string last_;
  std::mutex mu_;
  std::atomic<int> readback_offset_us_{0};
  std::atomic<bool> stop_{false}, silent_{false};
  std::atomic<uint64_t> moves_{0}, queries_{0}, malformed_{0};
  std::thread thread_;
};

}  // namespace poise::emu
