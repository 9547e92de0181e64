#include "drivers/ssc32/ssc32.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "drivers/ssc32/ssc32_command.hpp"

namespace poise::hw {

Ssc32::Ssc32(Ssc32Config config)
    : config_(std::move(config)),
      ch_(config_.channels.size() + config_.held.size()),
      pw_(config_.channels.size() + config_.held.size()),
      text_(16 * (config_.channels.size() + config_.held.size()) + 16),
      sent_us_(config_.channels.size(), -1),
      prev_us_(config_.channels.size(), -1),
      query_lo_us_(config_.channels.size(), -1),
      query_hi_us_(config_.channels.size(), -1) {}

void Ssc32::check_readback() {
  const auto& got = reply_.pulse_us();
  for (std::size_t i = 0; i < query_lo_us_.size(); ++i) {
    if (query_lo_us_[i] < 0) continue;  // nothing sent on this channel yet
    if (got[i] < query_lo_us_[i] - kSsc32ReadbackToleranceUs ||
        got[i] > query_hi_us_[i] + kSsc32ReadbackToleranceUs) {
      ++local_.readback_mismatches;
      return;
    }
  }
}

void Ssc32::fold() {
  const Ssc32ReplyStats& r = reply_.stats();
  local_.replies_ok = r.replies_ok;
  local_.unexpected_bytes = r.unexpected_bytes;
  local_.out_of_range = r.out_of_range;
  local_.reply_timeouts = r.truncated;
  stats_.store_all(local_);
}

void Ssc32::on_open(SerialLink& /*link*/, int64_t now_ns) {
  next_move_ns_ = now_ns;
  moves_since_query_ = 0;
  send_held_ = true;
  std::fill(sent_us_.begin(), sent_us_.end(), -1);
  std::fill(prev_us_.begin(), prev_us_.end(), -1);
}

void Ssc32::on_close() {
  reply_.timeout();
  fold();
}

void Ssc32::on_bytes(const uint8_t* data, std::size_t n, int64_t /*t_rx_ns*/) {
  for (std::size_t i = 0; i < n; ++i) {
    if (reply_.push(data[i])) check_readback();
  }
  fold();
}

int64_t Ssc32::on_tick(SerialLink& link, int64_t now_ns) {
  const int64_t period_ns = static_cast<int64_t>(std::llround(1e9 / config_.rate_hz));
  if (reply_.awaiting() &&
      now_ns - query_sent_ns_ >= int64_t{config_.reply_timeout_ms} * 1'000'000) {
    reply_.timeout();
  }
  if (now_ns >= next_move_ns_) {
    next_move_ns_ += period_ns;
    if (next_move_ns_ < now_ns) next_move_ns_ = now_ns + period_ns;
    commands_.read(cmd_);
    if (commands_.has_value() && !ch_.empty()) {
      int n = 0;
      for (std::size_t i = 0; i < config_.channels.size(); ++i) {
        const Ssc32Channel& c = config_.channels[i];
        if (c.joint >= cmd_.n_joints) {
          ++local_.missing_joint;
          continue;
        }
        const ServoPulse p = servo_pulse_us(c.map, cmd_.q_rad[c.joint], sent_us_[i]);
        if (p.clamped) ++local_.clamped;
        if (p.held) ++local_.held;
        if (p.us <= 0) continue;  // NaN before any pulse: nothing to hold, the channel waits
        prev_us_[i] = sent_us_[i] < 0 ? p.us : sent_us_[i];
        sent_us_[i] = p.us;
        ch_[n] = c.channel;
        pw_[n] = p.us;
        ++n;
      }
      const int n_moving = n;
      if (send_held_) {
        for (const Ssc32Held& h : config_.held) {
          ch_[n] = h.channel;
          pw_[n] = std::clamp(h.pulse_us, kSsc32MinPulseUs, kSsc32MaxPulseUs);
          ++n;
        }
      }
      const int t_ms = config_.move_time_ms > 0
                           ? config_.move_time_ms
                           : static_cast<int>(std::llround(1000.0 / config_.rate_hz));
      const std::size_t len =
          format_group_move(text_.data(), text_.size(), ch_.data(), pw_.data(), n, t_ms);
      if (n > 0 && len > 0 && link.write(reinterpret_cast<const uint8_t*>(text_.data()), len)) {
        ++local_.moves_sent;
        ++moves_since_query_;
        if (n > n_moving) send_held_ = false;
      }
      if (config_.query_every > 0 && !reply_.awaiting() &&
          moves_since_query_ >= static_cast<uint64_t>(config_.query_every)) {
        for (std::size_t i = 0; i < config_.channels.size(); ++i) {
          ch_[i] = config_.channels[i].channel;
        }
        const int nq = static_cast<int>(config_.channels.size());
        const std::size_t qlen = format_query_pulse(text_.data(), text_.size(), ch_.data(), nq);
        if (qlen > 0 && link.write(reinterpret_cast<const uint8_t*>(text_.data()), qlen)) {
          reply_.expect(nq);
          for (std::size_t i = 0; i < sent_us_.size(); ++i) {
            query_lo_us_[i] = std::min(prev_us_[i], sent_us_[i]);
            query_hi_us_[i] = std::max(prev_us_[i], sent_us_[i]);
          }
          query_sent_ns_ = now_ns;
          ++local_.queries_sent;
          moves_since_query_ = 0;
        }
      }
    }
  }
  fold();
  int64_t next = next_move_ns_;
  if (reply_.awaiting()) {
    next = std::min(next, query_sent_ns_ + int64_t{config_.reply_timeout_ms} * 1'000'000);
  }
  return next;
}

}  // namespace poise::hw
