#include "drivers/hw/hw_robot.hpp"

#include <utility>

namespace poise::hw {

HwRobot::HwRobot(HwRobotConfig config) : config_(std::move(config)) {
  if (config_.board_enabled) {
    board_ = std::make_unique<CurrentBoard>(config_.board);
    board_link_ = std::make_unique<SerialLink>(config_.board_link, *board_);
  }
  if (config_.imu_source == ImuSource::kI2c) {
    i2c_imu_ = std::make_unique<I2cImu>(config_.i2c_imu);
    imu_box_ = &i2c_imu_->readings();
  } else if (config_.imu_source == ImuSource::kSerial && board_) {
    imu_box_ = &board_->imu();
  }
  if (config_.servo_kind == ServoKind::kSsc32) {
    ssc32_ = std::make_unique<Ssc32>(config_.ssc32);
    servo_link_ = std::make_unique<SerialLink>(config_.servo_link, *ssc32_);
  } else if (config_.servo_kind == ServoKind::kDynamixel) {
    dxl_ = std::make_unique<DxlBus>(config_.dxl);
    servo_link_ = std::make_unique<SerialLink>(config_.servo_link, *dxl_);
  }
}

HwRobot::~HwRobot() { deactivate(); }

void HwRobot::activate() {
  if (board_link_) board_link_->start();
  if (i2c_imu_) i2c_imu_->start();
  if (servo_link_) servo_link_->start();
}

void HwRobot::deactivate() {
  if (servo_link_) servo_link_->stop();
  if (i2c_imu_) i2c_imu_->stop();
  if (board_link_) board_link_->stop();
}

uint32_t HwRobot::age_flags(bool have, int64_t t_rx_ns, int64_t t_ns, int64_t max_age_ns,
                            uint32_t flags) {
  if (!have) return kSampleMissing;
  if (t_ns - t_rx_ns > max_age_ns) flags |= kSampleStale;
  return flags;
}

bool HwRobot::link_lost(const SerialLink* link, int64_t t_ns, int64_t& down_since_ns) const {
  if (link == nullptr || link->connected()) {
    down_since_ns = -1;
    return false;
  }
  if (down_since_ns < 0) down_since_ns = t_ns;
  return t_ns - down_since_ns >= config_.device_lost_after_ns;
}

void HwRobot::count_flags(uint32_t flags, uint64_t HwSampleStats::*stale,
                          uint64_t HwSampleStats::*missing, uint64_t HwSampleStats::*rejected) {
  if (flags & kSampleMissing) samples_.add(missing);
  if (flags & kSampleStale) samples_.add(stale);
  if (rejected != nullptr && (flags & (kSampleCorrupt | kSampleOutOfRange))) samples_.add(rejected);
}

void HwRobot::count_lost(bool lost, bool& was_lost, uint64_t HwSampleStats::*went,
                         uint64_t HwSampleStats::*back) {
  if (lost != was_lost) samples_.add(lost ? went : back);
  was_lost = lost;
}

void HwRobot::read(int64_t t_ns, SensorFrame& out) {
  out.fault = kDriverFaultNone;

  if (board_) {
    board_->currents().read(current_);
    out.current = current_;
    out.current.flags = age_flags(board_->currents().has_value(), current_.t_rx_ns, t_ns,
                                  config_.current_max_age_ns, current_.flags);
    count_flags(out.current.flags, &HwSampleStats::current_stale,
                &HwSampleStats::current_missing, &HwSampleStats::current_rejected);
  } else {
    out.current = CurrentCounts{};  // kSampleMissing
  }

  if (imu_box_ != nullptr) {
    imu_box_->read(imu_);
    out.imu = imu_;
    out.imu.flags =
        age_flags(imu_box_->has_value(), imu_.t_rx_ns, t_ns, config_.imu_max_age_ns, imu_.flags);
    count_flags(out.imu.flags, &HwSampleStats::imu_stale, &HwSampleStats::imu_missing,
                &HwSampleStats::imu_rejected);
  } else {
    out.imu = ImuReading{};
  }

  if (dxl_) {
    dxl_->feedback().read(joints_);
    out.joints = joints_;
    out.joints.flags = age_flags(dxl_->feedback().has_value(), joints_.t_rx_ns, t_ns,
                                 config_.joints_max_age_ns, joints_.flags);
    count_flags(out.joints.flags, &HwSampleStats::joints_stale, &HwSampleStats::joints_missing,
                nullptr);
  } else {
    out.joints = JointFeedback{};  // hobby servos report nothing
  }

  const bool board_lost = link_lost(board_link_.get(), t_ns, board_down_since_ns_);
  const bool servos_lost = link_lost(servo_link_.get(), t_ns, servo_down_since_ns_);
  count_lost(board_lost, board_lost_, &HwSampleStats::board_lost, &HwSampleStats::board_back);
  count_lost(servos_lost, servos_lost_, &HwSampleStats::servos_lost, &HwSampleStats::servos_back);
  if (board_lost || servos_lost) out.fault |= kDriverFaultDeviceLost;
}

void HwRobot::write(int64_t /*t_ns*/, const JointCommand& cmd) {
  if (ssc32_) ssc32_->commands().publish(cmd);
  if (dxl_) dxl_->commands().publish(cmd);
}

}  // namespace poise::hw
