#include "drivers/hw/link_health.hpp"

#include <cstdio>

namespace poise::hw {
namespace {

void add(std::vector<LinkCounter>& out, const char* device, const char* name, uint64_t v) {
  out.push_back(LinkCounter{device, name, v});
}

void add_serial(std::vector<LinkCounter>& out, const char* device, const SerialLink& link) {
  const SerialLinkStats s = link.stats();
  add(out, device, "connected", link.connected() ? 1 : 0);
  add(out, device, "opens", s.opens);
  add(out, device, "open_failures", s.open_failures);
  add(out, device, "disconnects", s.disconnects);
  add(out, device, "bytes_rx", s.bytes_rx);
  add(out, device, "bytes_tx", s.bytes_tx);
  add(out, device, "write_errors", s.write_errors);
}

std::string fmt(const char* f, unsigned long long a, unsigned long long b = 0,
                unsigned long long c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// "up", "down" (open before, closed now) or "absent" (never opened).
const char* link_state(const SerialLink& link) {
  if (link.connected()) return "up";
  return link.stats().opens > 0 ? "down" : "absent";
}

}  // namespace

uint64_t rejected_frames(const CurrentBoardStats& s) {
  return s.bad_digit + s.truncated + s.overlong + s.out_of_range + s.bad_header + s.crc_errors +
         s.channel_mismatch;
}

void HwRobot::link_counters(std::vector<LinkCounter>& out) const {
  if (board_) {
    const CurrentBoardStats s = board_->stats();
    add(out, "current_board", "frames", s.samples);
    add(out, "current_board", "imu_frames", s.imu_samples);
    add(out, "current_board", "rejected", rejected_frames(s));
    add(out, "current_board", "crc_errors", s.crc_errors);
    add(out, "current_board", "bad_header", s.bad_header);
    add(out, "current_board", "truncated", s.truncated);
    add(out, "current_board", "out_of_range", s.out_of_range);
    add(out, "current_board", "channel_mismatch", s.channel_mismatch);
    add(out, "current_board", "bad_digit", s.bad_digit);
    add(out, "current_board", "overlong", s.overlong);
    add(out, "current_board", "garbage_bytes", s.garbage_bytes);
    add(out, "current_board", "seq_gaps", s.seq_gaps);
    add(out, "current_board", "polls", s.polls);
    add(out, "current_board", "timeouts", s.timeouts);
    add_serial(out, "current_board.serial", *board_link_);
  }
  if (i2c_imu_) {
    const I2cImuStats s = i2c_imu_->stats();
    add(out, "imu.i2c", "samples", s.samples);
    add(out, "imu.i2c", "open_failures", s.open_failures);
    add(out, "imu.i2c", "init_failures", s.init_failures);
    add(out, "imu.i2c", "wrong_id", s.wrong_id);
    add(out, "imu.i2c", "read_errors", s.read_errors);
    add(out, "imu.i2c", "out_of_range", s.out_of_range);
    add(out, "imu.i2c", "reinits", s.reinits);
  }
  if (ssc32_) {
    const Ssc32Stats s = ssc32_->stats();
    add(out, "ssc32", "moves_sent", s.moves_sent);
    add(out, "ssc32", "clamped", s.clamped);
    add(out, "ssc32", "missing_joint", s.missing_joint);
    add(out, "ssc32", "queries_sent", s.queries_sent);
    add(out, "ssc32", "replies_ok", s.replies_ok);
    add(out, "ssc32", "reply_timeouts", s.reply_timeouts);
    add(out, "ssc32", "unexpected_bytes", s.unexpected_bytes);
    add(out, "ssc32", "out_of_range", s.out_of_range);
    add(out, "ssc32", "readback_mismatches", s.readback_mismatches);
  }
  if (dxl_) {
    const DxlStats s = dxl_->stats();
    add(out, "dynamixel", "cycles", s.cycles);
    add(out, "dynamixel", "feedback_ok", s.feedback_ok);
    add(out, "dynamixel", "goal_writes", s.goal_writes);
    add(out, "dynamixel", "clamped", s.clamped);
    add(out, "dynamixel", "timeouts", s.timeouts);
    add(out, "dynamixel", "status_errors", s.status_errors);
    add(out, "dynamixel", "unexpected", s.unexpected);
    add(out, "dynamixel", "garbage_bytes", s.garbage_bytes);
    add(out, "dynamixel", "bad_length", s.bad_length);
    add(out, "dynamixel", "crc_errors", s.crc_errors);
    add(out, "dynamixel", "bad_stuffing", s.bad_stuffing);
  }
  if (servo_link_) add_serial(out, ssc32_ ? "ssc32.serial" : "dynamixel.serial", *servo_link_);
  const HwSampleStats s = samples_.snapshot();
  add(out, "samples", "current_stale", s.current_stale);
  add(out, "samples", "current_missing", s.current_missing);
  add(out, "samples", "current_rejected", s.current_rejected);
  add(out, "samples", "imu_stale", s.imu_stale);
  add(out, "samples", "imu_missing", s.imu_missing);
  add(out, "samples", "imu_rejected", s.imu_rejected);
  add(out, "samples", "joints_stale", s.joints_stale);
  add(out, "samples", "joints_missing", s.joints_missing);
  add(out, "samples", "board_lost", s.board_lost);
  add(out, "samples", "board_back", s.board_back);
  add(out, "samples", "servos_lost", s.servos_lost);
  add(out, "samples", "servos_back", s.servos_back);
}

LinkHealthMonitor::LinkHealthMonitor(const HwRobot& robot) : robot_(robot) {
  if (const CurrentBoard* b = robot_.current_board()) board_ = b->stats();
  samples_ = robot_.sample_stats();
  if (const Ssc32* s = robot_.ssc32()) ssc32_ = s->stats();
  if (const DxlBus* d = robot_.dynamixel()) dxl_ = d->stats();
  if (const I2cImu* i = robot_.i2c_imu()) i2c_ = i->stats();
}

bool LinkHealthMonitor::poll(std::string& line) {
  std::string state;  // what is compared between polls
  std::string text;   // the same, with the counts
  const auto put = [&](const std::string& x) {
    state += x;
    text += x;
  };
  const HwSampleStats smp = robot_.sample_stats();
  if (const CurrentBoard* b = robot_.current_board()) {
    const CurrentBoardStats s = b->stats();
    put(std::string("current_board ") + link_state(*robot_.board_link()));
    if (rejected_frames(s) > rejected_frames(board_)) put(" rejecting");
    if (s.timeouts > board_.timeouts) put(" silent");
    if (smp.current_stale > samples_.current_stale) put(" stale");
    text += fmt(" (%llu frames, %llu rejected, %llu stale)", s.samples, rejected_frames(s),
                  smp.current_stale);
    board_ = s;
  } else {
    put("current_board none");
  }
  put("; imu ");
  if (robot_.i2c_imu() != nullptr || robot_.config().imu_source == ImuSource::kSerial) {
    const bool missing = smp.imu_missing > samples_.imu_missing;
    if (missing) {
      put("missing");
    } else if (smp.imu_stale > samples_.imu_stale) {
      put("stale");
    } else {
      put("fresh");
    }
    if (const I2cImu* imu = robot_.i2c_imu()) {
      const I2cImuStats s = imu->stats();
      if (s.read_errors > i2c_.read_errors) put(" read-errors");
      i2c_ = s;
    }
  } else {
    put("none");
  }
  if (const Ssc32* ssc = robot_.ssc32()) {
    const Ssc32Stats s = ssc->stats();
    put(std::string("; ssc32 ") + link_state(*robot_.servo_link()));
    if (s.reply_timeouts > ssc32_.reply_timeouts) put(" not-answering");
    if (s.readback_mismatches > ssc32_.readback_mismatches) put(" mismatching");
    text += fmt(" (%llu moves, %llu/%llu read-backs,", s.moves_sent, s.replies_ok,
                  s.queries_sent) +
              fmt(" %llu mismatches)", s.readback_mismatches);
    ssc32_ = s;
  } else if (const DxlBus* dxl = robot_.dynamixel()) {
    const DxlStats s = dxl->stats();
    put(std::string("; dynamixel ") + link_state(*robot_.servo_link()));
    if (s.timeouts > dxl_.timeouts) put(" not-answering");
    if (s.crc_errors > dxl_.crc_errors) put(" rejecting");
    text += fmt(" (%llu cycles, %llu answered, %llu CRC errors)", s.cycles, s.feedback_ok,
                  s.crc_errors);
    dxl_ = s;
  }
  samples_ = smp;
  const bool changed = first_ || state != state_;
  first_ = false;
  state_ = state;
  line = "link: " + text;
  return changed;
}

}  // namespace poise::hw
