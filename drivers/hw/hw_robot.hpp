#pragma once
// The real robot behind RobotIo: current-sense board, IMU (i2c-dev or serial) and servos
// (SSC-32 or a Dynamixel bus), each served by its own IO thread.
//
// read() and write() are RT-safe: they only read and publish latest-value mailboxes and
// atomics (no system call, no lock, no allocation; tests/drivers_hw proves it with
// AllocScope). read() stamps nothing itself: every sample carries the CLOCK_MONOTONIC time
// its bytes arrived, and read() flags it kSampleStale when t_ns minus that exceeds the
// configured age, or kSampleMissing when none ever arrived. So t_ns must be CLOCK_MONOTONIC
// (the real-time loop's clock), not a virtual clock.

#include <cstdint>
#include <memory>
#include <vector>

#include "drivers/hw/hw_robot_config.hpp"
#include "drivers/io/robot_io.hpp"
#include "drivers/serial/counter_block.hpp"

namespace poise::hw {

// What the RT thread saw of the samples, counted in read() (one count per cycle).
struct HwSampleStats {
  uint64_t current_stale = 0;     // cycles whose current sample was older than max_age
  uint64_t current_missing = 0;   // cycles with no current sample ever received
  uint64_t current_rejected = 0;  // cycles whose current sample was a rejected frame's
  uint64_t imu_stale = 0;
  uint64_t imu_missing = 0;
  uint64_t imu_rejected = 0;
  uint64_t joints_stale = 0;  // Dynamixel feedback only
  uint64_t joints_missing = 0;
  uint64_t board_lost = 0;  // the board's link down for device_lost_after (kDriverFaultDeviceLost)
  uint64_t board_back = 0;  // ... and up again
  uint64_t servos_lost = 0;
  uint64_t servos_back = 0;
};

class HwRobot final : public RobotIo {
 public:
  explicit HwRobot(HwRobotConfig config);
  ~HwRobot() override;
  HwRobot(const HwRobot&) = delete;
  HwRobot& operator=(const HwRobot&) = delete;

  // Not RT-safe: start / stop the IO threads.
  void activate() override;
  void deactivate() override;

  // RT-safe.
  void read(int64_t t_ns, SensorFrame& out) override;
  // RT-safe: the servo IO thread sends the latest command at its own rate.
  void write(int64_t t_ns, const JointCommand& cmd) override;

  // Counters, from any thread (telemetry, tests). Null where the device is not configured.
  const CurrentBoard* current_board() const { return board_.get(); }
  const SerialLink* board_link() const { return board_link_.get(); }
  const I2cImu* i2c_imu() const { return i2c_imu_.get(); }
  const Ssc32* ssc32() const { return ssc32_.get(); }
  const DxlBus* dynamixel() const { return dxl_.get(); }
  const SerialLink* servo_link() const { return servo_link_.get(); }
  const HwRobotConfig& config() const { return config_; }
  HwSampleStats sample_stats() const { return samples_.snapshot(); }
  void link_counters(std::vector<LinkCounter>& out) const override;

 private:
  // Marks a sample's flags from its age (and absence) at loop time t_ns.
  static uint32_t age_flags(bool have, int64_t t_rx_ns, int64_t t_ns, int64_t max_age_ns,
                            uint32_t flags);
  bool link_lost(const SerialLink* link, int64_t t_ns, int64_t& down_since_ns) const;
  // Counts the cycle's sample flags into the given fields.
  void count_flags(uint32_t flags, uint64_t HwSampleStats::*stale,
                   uint64_t HwSampleStats::*missing, uint64_t HwSampleStats::*rejected);
  void count_lost(bool lost, bool& was_lost, uint64_t HwSampleStats::*went,
                  uint64_t HwSampleStats::*back);

  HwRobotConfig config_;
  std::unique_ptr<CurrentBoard> board_;
  std::unique_ptr<SerialLink> board_link_;
  std::unique_ptr<I2cImu> i2c_imu_;
  std::unique_ptr<Ssc32> ssc32_;
  std::unique_ptr<DxlBus> dxl_;
  std::unique_ptr<SerialLink> servo_link_;
  rt::Mailbox<ImuReading>* imu_box_ = nullptr;
  // RT thread's copies of the latest values (mailbox reads refresh them).
  CurrentCounts current_;
  ImuReading imu_;
  JointFeedback joints_;
  int64_t board_down_since_ns_ = -1;
  int64_t servo_down_since_ns_ = -1;
  bool board_lost_ = false, servos_lost_ = false;  // RT thread's
  CounterBlock<HwSampleStats> samples_;
};

}  // namespace poise::hw
