#pragma once
// What the telemetry publisher is told at start-up: the DDS domain and its Cyclone
// configuration, which topics to publish and how often, and the ROS 2-compatible option.
// Loaded from YAML (a `telemetry:` section or a file holding just that section); any bad or
// unknown field is a ConfigError naming the file and the field.

#include <cstdint>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace poise {

// Publish every Nth cycle (cycle index % N == 0) on each per-cycle topic; 0 turns it off.
struct TopicDecimation {
  uint32_t currents = 1;
  uint32_t commands = 1;
  uint32_t imu = 1;
  uint32_t estimates = 1;
  uint32_t state = 1;
  uint32_t timing = 1;
};

// ROS 2-compatible topics: rt/<ns>/joint_states and rt/<ns>/external_torque
// (sensor_msgs/JointState: position = commanded angle, effort = external torque estimate) and
// rt/<ns>/imu (sensor_msgs/Imu).
struct Ros2Config {
  bool enabled = false;
  std::string ns = "poise";
  std::string imu_frame_id = "imu_link";
  uint32_t joint_states = 10;  // decimation, as in TopicDecimation
  uint32_t imu = 10;
  uint32_t external_torque = 10;
};

struct TelemetryConfig {
  bool enabled = true;
  uint32_t domain_id = 0;
  // Cyclone DDS XML file. Empty: found by effective_dds_config (the shipped loopback.xml
  // unless the environment says otherwise). POISE_DDS_CONFIG, when set, overrides this field.
  std::string dds_config;
  std::string topic_prefix = "poise";  // native topics are <prefix>/currents, ...
  TopicDecimation decimation;
  uint32_t event_history = 64;       // events kept for late-joining monitors
  uint32_t poll_period_us = 1000;    // how long the thread sleeps when both rings are empty
  uint32_t status_period_ms = 1000;  // status (with drop counts) republished this often
  uint32_t max_batch = 32;           // records drained per wake-up before looking at events
  // poised waits this long at start-up for a reader on every published topic before its loop
  // starts, so that a monitor started first sees the run from its first cycle; 0: no wait.
  uint32_t wait_for_readers_ms = 0;
  Ros2Config ros2;
};

// Parses a `telemetry:` mapping. `file` names the source in errors; relative dds_config paths
// are resolved against base_dir (the YAML file's folder).
TelemetryConfig parse_telemetry_config(const YAML::Node& node, const std::string& file,
                                       const std::string& base_dir);

// Loads a YAML file whose top level either is the telemetry mapping or has a `telemetry:` key.
TelemetryConfig load_telemetry_config(const std::string& file);

// The Cyclone configuration file to use, found the same way by the controller and by every
// tool, so that a monitor started with no flags sees a controller started with its defaults:
// POISE_DDS_CONFIG if set; else `configured` (the YAML's dds_config, a tool's --dds-config);
// else, when CYCLONEDDS_URI is set, "" (Cyclone's default, which reads it); else the shipped
// loopback.xml (shipped_dds_config()).
std::string effective_dds_config(const std::string& configured);

// config/dds/loopback.xml as installed (<prefix>/etc/poise, /etc/poise for a /usr prefix;
// found from the running executable) or, in a build tree, the source tree's; "" when neither exists.
std::string shipped_dds_config();

}  // namespace poise
