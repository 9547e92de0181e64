#include "drivers/hw/hw_robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "drivers/ssc32/ssc32_command.hpp"
#include "estimators/model/robot_model.hpp"
#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::hw {
namespace {

using yaml::Fields;

int64_t ms_field(const Fields& f, const std::string& key, double fallback_ms) {
  return static_cast<int64_t>(std::llround(f.number(key, 0.1, 60000.0, fallback_ms) * 1e6));
}

SerialLinkConfig link_fields(const Fields& f, int default_baud) {
  SerialLinkConfig l;
  l.path = f.get<std::string>("device");
  if (l.path.empty()) f.fail("device", "must not be empty");
  l.baud = f.get<int>("baud", default_baud);
  if (!baud_to_speed(l.baud))
    f.fail("baud", "not a baud rate Linux supports: " + std::to_string(l.baud));
  return l;
}

// The SSC-32's channels: every joint of the description on its servo channel, through the
// one pulse mapping (RobotModel::servo_map), and the held servos.
void ssc32_from_robot(const model::RobotModel& robot, const Fields& servos, Ssc32Config& out) {
  if (robot.servo.min_us < kSsc32MinPulseUs || robot.servo.max_us > kSsc32MaxPulseUs) {
    throw ConfigError(robot.yaml_path, "servo", "min_us..max_us must lie within the SSC-32's " +
                                                    std::to_string(kSsc32MinPulseUs) + ".." +
                                                    std::to_string(kSsc32MaxPulseUs) + " us");
  }
  for (int j = 0; j < robot.nq(); ++j) {
    out.channels.push_back(
        {j, robot.joints[static_cast<size_t>(j)].servo_channel, robot.servo_map(j)});
  }
  for (const model::HeldServo& h : robot.held_servos) {
    out.held.push_back({h.servo_channel, h.pulse_us});
  }
  if (out.channels.empty()) servos.fail("kind", "ssc32: the robot description has no joints");
}

void dxl_from_list(const Fields& servos, const model::RobotModel& robot, DxlConfig& out) {
  const Fields joints = servos.at("joints");
  if (!joints.node().IsSequence() || joints.size() == 0)
    servos.fail("joints", "a non-empty list is needed");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Fields j = joints[i];
    j.known({"joint", "id", "zero_ticks", "direction", "current_A_per_lsb"});
    DxlJoint d;
    d.joint = j.integer("joint", 0, robot.nq() - 1, 0);
    d.id = static_cast<uint8_t>(j.integer("id", 0, 252, 1));
    d.zero_ticks = j.integer("zero_ticks", -1'000'000, 1'000'000, 2048);
    d.direction = j.integer("direction", -1, 1, 1);
    if (d.direction == 0) j.fail("direction", "must be +1 or -1");
    d.current_A_per_lsb = j.number("current_A_per_lsb", 1e-6, 1.0, 0.00269);
    // The description's limits, the ones the output limiter applies: the driver's clamp is a
    // guard that never acts on a limited command.
    d.q_min_rad = robot.joints[static_cast<size_t>(d.joint)].lower_rad;
    d.q_max_rad = robot.joints[static_cast<size_t>(d.joint)].upper_rad;
    out.joints.push_back(d);
  }
}

}  // namespace

HwRobotConfig parse_hw_robot_config(const YAML::Node& node, const std::string& file,
                                    const model::RobotModel& robot) {
  const Fields top(node, file, "hw");
  if (!node.IsDefined() || !node.IsMap()) top.fail("", "missing or not a mapping");
  if (top.has("robot")) {
    top.fail("robot", "the robot description is the one the program loaded (poised's robot:); "
                      "remove this key");
  }
  top.known({"device_lost_after_ms", "current_board", "imu", "servos"});
  HwRobotConfig cfg;
  cfg.device_lost_after_ns = ms_field(top, "device_lost_after_ms", 1000);

  const Fields board = top.at("current_board");
  board.known({"enabled", "device", "baud", "protocol", "channels", "poll_hz", "max_age_ms"});
  if (top.has("current_board") && board.get<bool>("enabled", true)) {
    cfg.board_enabled = true;
    cfg.board_link = link_fields(board, 115200);
    const std::string proto = board.choice("protocol", {"framed", "legacy"}, "framed");
    cfg.board.protocol =
        proto == "legacy" ? BoardProtocolKind::kLegacy : BoardProtocolKind::kFramed;
    const int sensed = static_cast<int>(robot.current_channels.size());
    cfg.board.n_channels = board.integer("channels", 1, kMaxCurrentChannels, sensed);
    if (cfg.board.n_channels != sensed) {
      board.fail("channels", "the robot description senses " + std::to_string(sensed) +
                                 " channels (" + robot.yaml_path + ", current_sense.channels)");
    }
    cfg.board.poll_hz = board.number("poll_hz", 1, 1000, 100);
    cfg.current_max_age_ns = ms_field(board, "max_age_ms", 50);
    // A legacy reply must fit the poll period on the line (10 bits a byte).
    if (cfg.board.protocol == BoardProtocolKind::kLegacy) {
      const double bytes_per_s = cfg.board.poll_hz * (4.0 * cfg.board.n_channels + 3);
      if (bytes_per_s * 10 > 0.9 * cfg.board_link.baud) {
        board.fail("poll_hz", "replies at this rate need more than 90% of the line at " +
                                  std::to_string(cfg.board_link.baud) + " baud");
      }
    }
  }

  const Fields imu = top.at("imu");
  imu.known({"source", "device", "gyro_address", "accel_address", "rate_hz", "max_age_ms"});
  const std::string src = imu.choice("source", {"none", "serial", "i2c"}, "none");
  cfg.imu_max_age_ns = ms_field(imu, "max_age_ms", 25);
  if (src == "serial") {
    if (!cfg.board_enabled || cfg.board.protocol != BoardProtocolKind::kFramed) {
      imu.fail("source", "serial IMU frames need a current_board with protocol: framed");
    }
    cfg.imu_source = ImuSource::kSerial;
  } else if (src == "i2c") {
    cfg.imu_source = ImuSource::kI2c;
    cfg.i2c_imu.device = imu.get<std::string>("device", "/dev/i2c-1");
    const int g = imu.integer("gyro_address", 0, 127, itg3200::kAddrAd0Low);
    if (g != itg3200::kAddrAd0Low && g != itg3200::kAddrAd0High) {
      imu.fail("gyro_address", "the ITG-3200 answers at 0x68 or 0x69 only");
    }
    const int a = imu.integer("accel_address", 0, 127, adxl345::kAddrAltLow);
    if (a != adxl345::kAddrAltLow && a != adxl345::kAddrAltHigh) {
      imu.fail("accel_address", "the ADXL345 answers at 0x53 or 0x1D only");
    }
    cfg.i2c_imu.chips.gyro_addr = static_cast<uint8_t>(g);
    cfg.i2c_imu.chips.accel_addr = static_cast<uint8_t>(a);
    cfg.i2c_imu.rate_hz = imu.number("rate_hz", 1, 1000, 200);
  }

  const Fields servos = top.at("servos");
  const std::string kind = servos.choice("kind", {"none", "ssc32", "dynamixel"}, "none");
  if (kind == "ssc32") {
    servos.known({"kind", "device", "baud", "rate_hz", "query_every"});
  } else {
    servos.known({"kind", "device", "baud", "rate_hz", "reply_timeout_ms", "torque_on_open",
                  "max_age_ms", "joints"});
  }
  if (kind == "ssc32") {
    cfg.servo_kind = ServoKind::kSsc32;
    cfg.servo_link = link_fields(servos, 115200);
    cfg.ssc32.rate_hz = servos.number("rate_hz", 1, 500, 50);
    cfg.ssc32.query_every = servos.integer("query_every", 0, 100000, 10);
    ssc32_from_robot(robot, servos, cfg.ssc32);  // channels unique: checked by the model
    // The move every period must fit the line with a margin for the QP queries.
    std::vector<int> ch;
    for (const Ssc32Channel& c : cfg.ssc32.channels) ch.push_back(c.channel);
    const std::size_t bytes =
        group_move_bytes(ch.data(), static_cast<int>(ch.size()),
                         static_cast<int>(std::lround(1000.0 / cfg.ssc32.rate_hz)));
    const double max_hz = max_move_rate_hz(cfg.servo_link.baud, bytes);
    if (cfg.ssc32.rate_hz > 0.8 * max_hz) {
      std::ostringstream s;
      s << "group moves of " << bytes << " bytes fit at most " << max_hz << " Hz at "
        << cfg.servo_link.baud << " baud; keep the rate under 80% of that";
      servos.fail("rate_hz", s.str());
    }
  } else if (kind == "dynamixel") {
    cfg.servo_kind = ServoKind::kDynamixel;
    cfg.servo_link = link_fields(servos, 1000000);
    cfg.dxl.rate_hz = servos.number("rate_hz", 1, 1000, 100);
    cfg.dxl.reply_timeout_ms = servos.integer("reply_timeout_ms", 1, 1000, 8);
    cfg.dxl.torque_on_open = servos.get<bool>("torque_on_open", true);
    cfg.joints_max_age_ns = ms_field(servos, "max_age_ms", 30);
    dxl_from_list(servos, robot, cfg.dxl);
    std::set<int> ids;
    for (const DxlJoint& j : cfg.dxl.joints) {
      if (!ids.insert(j.id).second)
        servos.fail("joints", "id " + std::to_string(j.id) + " used twice");
    }
  }
  return cfg;
}

HwRobotConfig load_hw_robot_config(const std::string& path, const model::RobotModel& robot) {
  const YAML::Node root = yaml::load_file(path);
  const YAML::Node hw = root.IsMap() && root["hw"] ? root["hw"] : root;
  return parse_hw_robot_config(hw, path, robot);
}

}  // namespace poise::hw
