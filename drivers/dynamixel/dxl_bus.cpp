#include "drivers/dynamixel/dxl_bus.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace poise::hw {

DxlPresent decode_present(const uint8_t* d) {
  DxlPresent p;
  p.current_raw = static_cast<int16_t>(d[0] | (d[1] << 8));
  p.velocity_raw = static_cast<int32_t>(static_cast<uint32_t>(d[2]) | (uint32_t{d[3]} << 8) |
                                        (uint32_t{d[4]} << 16) | (uint32_t{d[5]} << 24));
  p.position_ticks = static_cast<int32_t>(static_cast<uint32_t>(d[6]) | (uint32_t{d[7]} << 8) |
                                          (uint32_t{d[8]} << 16) | (uint32_t{d[9]} << 24));
  return p;
}

double ticks_to_rad(const DxlJoint& j, int32_t ticks) {
  return j.direction * static_cast<double>(ticks - j.zero_ticks) * (2.0 * std::numbers::pi) /
         dxl::kTicksPerTurn;
}

int32_t rad_to_ticks(const DxlJoint& j, double q_rad, bool& clamped) {
  const double qc = std::clamp(q_rad, j.q_min_rad, j.q_max_rad);
  clamped = qc != q_rad;
  return j.zero_ticks + static_cast<int32_t>(std::lround(j.direction * qc * dxl::kTicksPerTurn /
                                                         (2.0 * std::numbers::pi)));
}

DxlBus::DxlBus(DxlConfig config)
    : config_(std::move(config)),
      ids_(config_.joints.size()),
      tx_(dxl::kMaxPacketBytes + 8 * config_.joints.size() + 64),
      goal_data_(4 * config_.joints.size()),
      answered_(config_.joints.size()),
      goal_ticks_(config_.joints.size(), 0),
      have_goal_(config_.joints.size(), false) {
  for (std::size_t i = 0; i < ids_.size(); ++i) ids_[i] = config_.joints[i].id;
  fb_.flags = kSampleMissing;
}

void DxlBus::fold() {
  const dxl::ParserStats& p = parser_.stats();
  local_.garbage_bytes = p.garbage_bytes;
  local_.bad_length = p.bad_length;
  local_.crc_errors = p.crc_errors;
  local_.bad_stuffing = p.bad_stuffing;
  stats_.store_all(local_);
}

void DxlBus::on_open(SerialLink& link, int64_t now_ns) {
  parser_.reset();
  awaiting_ = false;
  next_cycle_ns_ = now_ns;
  if (config_.torque_on_open && !ids_.empty()) {
    std::vector<uint8_t> one(ids_.size(), 1);  // IO thread, once per open: allocation is fine
    const std::size_t n = dxl::build_sync_write(tx_.data(), tx_.size(), dxl::kAddrTorqueEnable, 1,
                                                ids_.data(), one.data(), ids_.size());
    if (n > 0) link.write(tx_.data(), n);
  }
}

void DxlBus::on_close() {
  awaiting_ = false;
  fold();
}

void DxlBus::end_cycle() {
  awaiting_ = false;
  if (n_answered_ == static_cast<int>(ids_.size())) {
    fb_.t_rx_ns = last_rx_ns_;
    fb_.flags = 0;
    ++local_.feedback_ok;
    fold();
    feedback_.publish(fb_);
  } else {
    ++local_.timeouts;
    parser_.reset();
  }
}

void DxlBus::on_bytes(const uint8_t* data, std::size_t n, int64_t t_rx_ns) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!parser_.push(data[i])) continue;
    const dxl::Packet& p = parser_.packet();
    if (!awaiting_ || p.instruction != dxl::kInstStatus || p.n_data() != kDxlReadLen) {
      ++local_.unexpected;
      continue;
    }
    const auto it = std::find(ids_.begin(), ids_.end(), p.id);
    const std::size_t k = static_cast<std::size_t>(it - ids_.begin());
    if (it == ids_.end() || answered_[k]) {
      ++local_.unexpected;
      continue;
    }
    if (p.error() != 0) ++local_.status_errors;  // the data is still current (e.g. overheat)
    const DxlJoint& j = config_.joints[k];
    const DxlPresent pr = decode_present(p.data());
    fb_.q_rad[j.joint] = ticks_to_rad(j, pr.position_ticks);
    if (!have_goal_[k]) {  // no goal yet: a NaN goal holds the servo where it is
      goal_ticks_[k] = pr.position_ticks;
      have_goal_[k] = true;
    }
    fb_.current_A[j.joint] = j.direction * pr.current_raw * j.current_A_per_lsb;
    answered_[k] = true;
    ++n_answered_;
    last_rx_ns_ = t_rx_ns;
    if (n_answered_ == static_cast<int>(ids_.size())) end_cycle();
  }
  fold();
}

int64_t DxlBus::on_tick(SerialLink& link, int64_t now_ns) {
  const int64_t timeout_ns = int64_t{config_.reply_timeout_ms} * 1'000'000;
  if (awaiting_ && now_ns - cycle_sent_ns_ >= timeout_ns) end_cycle();
  if (!awaiting_ && now_ns >= next_cycle_ns_ && !ids_.empty()) {
    const int64_t period_ns = static_cast<int64_t>(std::llround(1e9 / config_.rate_hz));
    next_cycle_ns_ += period_ns;
    if (next_cycle_ns_ < now_ns) next_cycle_ns_ = now_ns + period_ns;
    if (commands_.read(cmd_)) {
      std::size_t n = 0;
      bool complete = true;  // a goal for every servo (the sync write sets them all)
      for (std::size_t k = 0; k < config_.joints.size(); ++k) {
        const DxlJoint& j = config_.joints[k];
        const double q = j.joint < cmd_.n_joints ? cmd_.q_rad[j.joint] : std::nan("");
        if (std::isfinite(q)) {
          bool clamped = false;
          goal_ticks_[k] = rad_to_ticks(j, q, clamped);
          have_goal_[k] = true;
          if (clamped) ++local_.clamped;
        } else {
          ++local_.held;
          complete = complete && have_goal_[k];
        }
        const auto t = static_cast<uint32_t>(goal_ticks_[k]);
        for (int b = 0; b < 4; ++b) goal_data_[4 * n + b] = static_cast<uint8_t>(t >> (8 * b));
        ++n;
      }
      const std::size_t len =
          complete ? dxl::build_sync_write(tx_.data(), tx_.size(), dxl::kAddrGoalPosition, 4,
                                           ids_.data(), goal_data_.data(), n)
                   : 0;
      if (len > 0 && link.write(tx_.data(), len)) ++local_.goal_writes;
    }
    const std::size_t len = dxl::build_sync_read(tx_.data(), tx_.size(), kDxlReadAddr, kDxlReadLen,
                                                 ids_.data(), ids_.size());
    if (len > 0 && link.write(tx_.data(), len)) {
      ++local_.cycles;
      std::fill(answered_.begin(), answered_.end(), false);
      n_answered_ = 0;
      fb_.n_joints = 0;
      for (const DxlJoint& j : config_.joints) {
        fb_.n_joints = static_cast<uint16_t>(std::max<int>(fb_.n_joints, j.joint + 1));
      }
      awaiting_ = true;
      cycle_sent_ns_ = now_ns;
    }
  }
  fold();
  return awaiting_ ? std::min(next_cycle_ns_, cycle_sent_ns_ + timeout_ns) : next_cycle_ns_;
}

}  // namespace poise::hw
