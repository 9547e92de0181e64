#include "drivers/hw/hw_robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>

#include "drivers/ssc32/ssc32_command.hpp"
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

// SSC-32 channels from the robot description's YAML (config/robots/*/<robot>.yaml).
void ssc32_from_robot(const std::string& robot_path, Ssc32Config& out) {
  const Fields root = Fields::load(robot_path);
  const Fields servo = root.at("servo");
  const double neutral = servo.number("neutral_us", 500, 2500, 1500);
  const double scale = servo.number("us_per_rad", 1, 10000, 2000.0 / std::numbers::pi);
  const Fields joints = root.list("joints");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Fields j = joints[i];
    Ssc32Channel c;
    c.joint = static_cast<int>(i);
    c.channel = j.integer("servo_channel", 0, kSsc32Channels - 1, 0);
    c.direction = j.integer("sign", -1, 1, 1);
    if (c.direction == 0) j.fail("sign", "must be +1 or -1");
    const double offset = j.number("offset_rad", -std::numbers::pi, std::numbers::pi, 0.0);
    // pulse = neutral + sign·scale·(q − offset), written as centre + sign·scale·q.
    c.centre_us = neutral - c.direction * scale * offset;
    c.us_per_rad = scale;
    c.q_min_rad =
        j.number("min_rad", -2 * std::numbers::pi, 2 * std::numbers::pi, -std::numbers::pi / 2);
    c.q_max_rad =
        j.number("max_rad", -2 * std::numbers::pi, 2 * std::numbers::pi, std::numbers::pi / 2);
    out.channels.push_back(c);
  }
  const Fields held = root.at("held_servos");
  if (held.node().IsSequence()) {
    for (std::size_t i = 0; i < held.size(); ++i) {
      const Fields h = held[i];
      out.held.push_back({h.integer("servo_channel", 0, kSsc32Channels - 1, 0),
                          h.integer("pulse_us", kSsc32MinPulseUs, kSsc32MaxPulseUs, 1500)});
    }
  }
}

void ssc32_from_list(const Fields& servos, Ssc32Config& out) {
  const Fields joints = servos.at("joints");
  if (!joints.node().IsSequence() || joints.size() == 0) {
    servos.fail("joints", "a non-empty list is needed when no robot file is given");
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Fields j = joints[i];
    Ssc32Channel c;
    c.joint = j.integer("joint", 0, kMaxJoints - 1, 0);
    c.channel = j.integer("channel", 0, kSsc32Channels - 1, 0);
    c.centre_us = j.number("centre_us", kSsc32MinPulseUs, kSsc32MaxPulseUs, 1500);
    c.direction = j.integer("direction", -1, 1, 1);
    if (c.direction == 0) j.fail("direction", "must be +1 or -1");
    c.us_per_rad = j.number("us_per_rad", 1, 10000, 2000.0 / std::numbers::pi);
    c.q_min_rad =
        j.number("min_rad", -2 * std::numbers::pi, 2 * std::numbers::pi, -std::numbers::pi / 2);
    c.q_max_rad =
        j.number("max_rad", -2 * std::numbers::pi, 2 * std::numbers::pi, std::numbers::pi / 2);
    if (c.q_min_rad >= c.q_max_rad) j.fail("min_rad", "must be below max_rad");
    out.channels.push_back(c);
  }
}

void dxl_from_list(const Fields& servos, DxlConfig& out) {
  const Fields joints = servos.at("joints");
  if (!joints.node().IsSequence() || joints.size() == 0)
    servos.fail("joints", "a non-empty list is needed");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Fields j = joints[i];
    DxlJoint d;
    d.joint = j.integer("joint", 0, kMaxJoints - 1, 0);
    d.id = static_cast<uint8_t>(j.integer("id", 0, 252, 1));
    d.zero_ticks = j.integer("zero_ticks", -1'000'000, 1'000'000, 2048);
    d.direction = j.integer("direction", -1, 1, 1);
    if (d.direction == 0) j.fail("direction", "must be +1 or -1");
    d.current_A_per_lsb = j.number("current_A_per_lsb", 1e-6, 1.0, 0.00269);
    d.q_min_rad = j.number("min_rad", -100, 100, -3.0);
    d.q_max_rad = j.number("max_rad", -100, 100, 3.0);
    if (d.q_min_rad >= d.q_max_rad) j.fail("min_rad", "must be below max_rad");
    out.joints.push_back(d);
  }
}

}  // namespace

HwRobotConfig parse_hw_robot_config(const YAML::Node& node, const std::string& file,
                                    const std::string& base_dir) {
  const Fields top(node, file, "hw");
  if (!node.IsDefined() || !node.IsMap()) top.fail("", "missing or not a mapping");
  HwRobotConfig cfg;
  cfg.device_lost_after_ns = ms_field(top, "device_lost_after_ms", 1000);

  const Fields board = top.at("current_board");
  if (top.has("current_board") && board.get<bool>("enabled", true)) {
    cfg.board_enabled = true;
    cfg.board_link = link_fields(board, 115200);
    const std::string proto = board.choice("protocol", {"framed", "legacy"}, "framed");
    cfg.board.protocol =
        proto == "legacy" ? BoardProtocolKind::kLegacy : BoardProtocolKind::kFramed;
    cfg.board.n_channels = board.integer("channels", 1, kMaxCurrentChannels, 11);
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
    cfg.servo_kind = ServoKind::kSsc32;
    cfg.servo_link = link_fields(servos, 115200);
    cfg.ssc32.rate_hz = servos.number("rate_hz", 1, 500, 50);
    cfg.ssc32.query_every = servos.integer("query_every", 0, 100000, 10);
    if (top.has("robot")) {
      std::filesystem::path p = top.get<std::string>("robot", "");
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      ssc32_from_robot(p.string(), cfg.ssc32);
    } else {
      ssc32_from_list(servos, cfg.ssc32);
    }
    std::set<int> used;
    for (const Ssc32Channel& c : cfg.ssc32.channels) {
      if (!used.insert(c.channel).second)
        servos.fail("joints", "channel " + std::to_string(c.channel) + " used twice");
    }
    for (const Ssc32Held& h : cfg.ssc32.held) {
      if (!used.insert(h.channel).second)
        servos.fail("joints", "held channel " + std::to_string(h.channel) + " is also driven");
    }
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
    dxl_from_list(servos, cfg.dxl);
    std::set<int> ids;
    for (const DxlJoint& j : cfg.dxl.joints) {
      if (!ids.insert(j.id).second)
        servos.fail("joints", "id " + std::to_string(j.id) + " used twice");
    }
  }
  return cfg;
}

HwRobotConfig load_hw_robot_config(const std::string& path) {
  const YAML::Node root = yaml::load_file(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const YAML::Node hw = root.IsMap() && root["hw"] ? root["hw"] : root;
  return parse_hw_robot_config(hw, path, dir.empty() ? "." : dir);
}

}  // namespace poise::hw
