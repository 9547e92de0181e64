#pragma once
// Configuration of the real robot's hardware: which devices, where, at what rate, and how
// old a sample may be before it counts as stale. Parsed and validated once at start-up;
// every bad field is a ConfigError naming the file, the field and what is wrong.
//
// The robot itself (joints, servo channels and calibration, held servos, current channels,
// joint limits) is not in this file: it is the RobotModel the program loaded (the one robot
// description), handed in, as ros2_control hands each component its HardwareInfo. The SSC-32
// drives every joint of the description on its servo channel; Dynamixel joints name theirs.
// Unknown keys are rejected (a typo must not keep a default).
//
// YAML (all under a top-level `hw:` key, or at the top level of a file of its own):
//
//   hw:
//     device_lost_after_ms: 1000   # a serial device down this long: kDriverFaultDeviceLost
//     current_board:               # omit (or enabled: false) for no current sensing
//       device: /dev/ttyACM0
//       baud: 115200
//       protocol: framed           # framed | legacy
//       channels: 11               # must be the description's current channels (default)
//       poll_hz: 100               # legacy only
//       max_age_ms: 50
//     imu:
//       source: serial             # serial (frames from the current board) | i2c | none
//       device: /dev/i2c-1         # i2c only
//       gyro_address: 0x68
//       accel_address: 0x53
//       rate_hz: 200               # i2c only
//       max_age_ms: 25
//     servos:
//       kind: ssc32                # ssc32 | dynamixel | none
//       device: /dev/ttyUSB0
//       baud: 115200
//       rate_hz: 50
//       query_every: 10            # ssc32: QP liveness query every N moves (0: never)
//       max_age_ms: 30             # dynamixel: joint feedback age limit
//       joints:                    # dynamixel only (limits: the description's)
//         - {joint: 0, id: 1, zero_ticks: 2048, direction: 1, current_A_per_lsb: 0.00269}

#include <cstdint>
#include <string>

#include "drivers/current_board/current_board.hpp"
#include "drivers/dynamixel/dxl_bus.hpp"
#include "drivers/imu/i2c_imu.hpp"
#include "drivers/serial/serial_link.hpp"
#include "drivers/ssc32/ssc32.hpp"

namespace YAML {
class Node;
}

namespace poise::model {
struct RobotModel;
}  // namespace poise::model

namespace poise::hw {

enum class ImuSource { kNone, kSerial, kI2c };
enum class ServoKind { kNone, kSsc32, kDynamixel };

struct HwRobotConfig {
  int64_t device_lost_after_ns = 1'000'000'000;

  bool board_enabled = false;
  SerialLinkConfig board_link;
  CurrentBoardConfig board;
  int64_t current_max_age_ns = 50'000'000;

  ImuSource imu_source = ImuSource::kNone;
  I2cImuConfig i2c_imu;
  int64_t imu_max_age_ns = 25'000'000;

  ServoKind servo_kind = ServoKind::kNone;
  SerialLinkConfig servo_link;
  Ssc32Config ssc32;
  DxlConfig dxl;
  int64_t joints_max_age_ns = 30'000'000;
};

// Not RT-safe. Throw ConfigError. robot: the loaded description the drivers take their views
// from (it must outlive nothing: the views are copied).
HwRobotConfig load_hw_robot_config(const std::string& path, const model::RobotModel& robot);
// node: the `hw:` mapping; file: for messages.
HwRobotConfig parse_hw_robot_config(const YAML::Node& node, const std::string& file,
                                    const model::RobotModel& robot);

}  // namespace poise::hw
