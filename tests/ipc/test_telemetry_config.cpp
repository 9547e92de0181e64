// Telemetry configuration from YAML: defaults, every field, and a ConfigError naming the
// field for anything wrong. Also poise-monitor's command line.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>

#include "ipc/telemetry/telemetry_config.hpp"
#include "rt/config_error.hpp"
#include "tools/monitor/monitor_options.hpp"

namespace poise {
namespace {

TelemetryConfig parse(const std::string& yaml) {
  return parse_telemetry_config(YAML::Load(yaml), "t.yaml", POISE_SOURCE_DIR "/config");
}

std::string field_of_error(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "t.yaml");
    return e.field();
  }
  return "(no error)";
}

TEST(TelemetryConfig, empty_section_gives_defaults) {
  const TelemetryConfig c = parse("{}");
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.domain_id, 0u);
  EXPECT_EQ(c.topic_prefix, "poise");
  EXPECT_EQ(c.decimation.currents, 1u);
  EXPECT_FALSE(c.ros2.enabled);
  EXPECT_TRUE(c.dds_config.empty());
}

TEST(TelemetryConfig, reads_every_field_and_resolves_dds_config_against_the_yaml_folder) {
  const TelemetryConfig c = parse(R"(
enabled: false
domain_id: 7
dds_config: dds/loopback.xml
topic_prefix: robot1/poise
event_history: 16
poll_period_us: 500
status_period_ms: 250
max_batch: 64
decimation: {currents: 2, commands: 3, imu: 4, estimates: 5, state: 6, timing: 0}
ros2: {enabled: true, namespace: tiger, imu_frame_id: neck, joint_states: 20, imu: 5,
       external_torque: 0}
)");
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.domain_id, 7u);
  EXPECT_EQ(c.dds_config, POISE_SOURCE_DIR "/config/dds/loopback.xml");
  EXPECT_EQ(c.topic_prefix, "robot1/poise");
  EXPECT_EQ(c.event_history, 16u);
  EXPECT_EQ(c.poll_period_us, 500u);
  EXPECT_EQ(c.status_period_ms, 250u);
  EXPECT_EQ(c.max_batch, 64u);
  EXPECT_EQ(c.decimation.currents, 2u);
  EXPECT_EQ(c.decimation.commands, 3u);
  EXPECT_EQ(c.decimation.imu, 4u);
  EXPECT_EQ(c.decimation.estimates, 5u);
  EXPECT_EQ(c.decimation.state, 6u);
  EXPECT_EQ(c.decimation.timing, 0u);
  EXPECT_TRUE(c.ros2.enabled);
  EXPECT_EQ(c.ros2.ns, "tiger");
  EXPECT_EQ(c.ros2.imu_frame_id, "neck");
  EXPECT_EQ(c.ros2.joint_states, 20u);
  EXPECT_EQ(c.ros2.imu, 5u);
  EXPECT_EQ(c.ros2.external_torque, 0u);
}

TEST(TelemetryConfig, bad_fields_are_config_errors_naming_the_field) {
  EXPECT_EQ(field_of_error("domain_id: 300"), "telemetry.domain_id");
  EXPECT_EQ(field_of_error("domain_id: -1"), "telemetry.domain_id");
  EXPECT_EQ(field_of_error("domain_id: seven"), "telemetry.domain_id");
  EXPECT_EQ(field_of_error("domian_id: 1"), "telemetry.domian_id");
  EXPECT_EQ(field_of_error("enabled: maybe"), "telemetry.enabled");
  EXPECT_EQ(field_of_error("dds_config: dds/nosuch.xml"), "telemetry.dds_config");
  EXPECT_EQ(field_of_error("topic_prefix: 'a b'"), "telemetry.topic_prefix");
  EXPECT_EQ(field_of_error("topic_prefix: /poise"), "telemetry.topic_prefix");
  EXPECT_EQ(field_of_error("event_history: 0"), "telemetry.event_history");
  EXPECT_EQ(field_of_error("decimation: {imu: -2}"), "telemetry.decimation.imu");
  EXPECT_EQ(field_of_error("decimation: {gyro: 2}"), "telemetry.decimation.gyro");
  EXPECT_EQ(field_of_error("decimation: 3"), "telemetry.decimation");
  EXPECT_EQ(field_of_error("ros2: {namespace: ''}"), "telemetry.ros2.namespace");
  EXPECT_EQ(field_of_error("ros2: {enabled: yes, imu: x}"), "telemetry.ros2.imu");
}

TEST(TelemetryConfig, load_accepts_a_telemetry_section_or_a_bare_mapping) {
  const std::string dir = ::testing::TempDir();
  const std::string a = dir + "/telemetry_a.yaml", b = dir + "/telemetry_b.yaml";
  std::ofstream(a) << "rate_hz: 1000\ntelemetry:\n  domain_id: 3\n";
  std::ofstream(b) << "domain_id: 4\n";
  EXPECT_EQ(load_telemetry_config(a).domain_id, 3u);
  EXPECT_EQ(load_telemetry_config(b).domain_id, 4u);
  EXPECT_THROW(load_telemetry_config(dir + "/nosuch.yaml"), ConfigError);
  std::ofstream(a) << "telemetry: [unclosed\n";
  EXPECT_THROW(load_telemetry_config(a), ConfigError);
}

// The shipped file names no Cyclone file: poised finds it as every tool does.
TEST(TelemetryConfig, shipped_file_loads_and_leaves_the_dds_config_to_effective_dds_config) {
  const TelemetryConfig c = load_telemetry_config(POISE_SOURCE_DIR "/config/dds/telemetry.yaml");
  EXPECT_EQ(c.dds_config, "");
  EXPECT_EQ(c.domain_id, 0u);
  EXPECT_EQ(c.wait_for_readers_ms, 0u);
  EXPECT_FALSE(c.ros2.enabled);
  EXPECT_EQ(c.decimation.currents, 1u);
}

// Environment, then the configured file, then Cyclone's own (CYCLONEDDS_URI), then the
// shipped loopback.xml, which a build tree finds in the source tree.
TEST(TelemetryConfig, effective_dds_config_falls_back_to_the_shipped_loopback_xml) {
  unsetenv("POISE_DDS_CONFIG");
  unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(shipped_dds_config(), POISE_SOURCE_DIR "/config/dds/loopback.xml");
  EXPECT_EQ(effective_dds_config(""), POISE_SOURCE_DIR "/config/dds/loopback.xml");
  EXPECT_EQ(effective_dds_config("/etc/a.xml"), "/etc/a.xml");
  setenv("CYCLONEDDS_URI", "file:///etc/cyclone.xml", 1);
  EXPECT_EQ(effective_dds_config(""), "");
  EXPECT_EQ(effective_dds_config("/etc/a.xml"), "/etc/a.xml");
  unsetenv("CYCLONEDDS_URI");
}

TEST(TelemetryConfig, poise_dds_config_environment_variable_overrides_the_file) {
  unsetenv("POISE_DDS_CONFIG");
  EXPECT_EQ(effective_dds_config("/etc/a.xml"), "/etc/a.xml");
  setenv("POISE_DDS_CONFIG", "/etc/network.xml", 1);
  EXPECT_EQ(effective_dds_config("/etc/a.xml"), "/etc/network.xml");
  unsetenv("POISE_DDS_CONFIG");
}

MonitorOptions parse_args(std::vector<const char*> args) {
  args.insert(args.begin(), "poise-monitor");
  return parse_monitor_options(static_cast<int>(args.size()), args.data());
}

TEST(MonitorOptions, parses_duration_csv_and_topic_lists) {
  const MonitorOptions o = parse_args({"--duration", "2.5", "--csv", "x.csv", "--topics",
                                       "currents,imu", "events", "--domain", "9", "--plain"});
  EXPECT_DOUBLE_EQ(o.duration_s, 2.5);
  EXPECT_EQ(o.csv_file, "x.csv");
  EXPECT_EQ(o.topics, (std::vector<TopicId>{TopicId::kCurrents, TopicId::kImu, TopicId::kEvents}));
  EXPECT_TRUE(o.domain_set);
  EXPECT_EQ(o.domain_id, 9u);
  EXPECT_TRUE(o.plain);
  EXPECT_TRUE(parse_args({}).topics.empty());
}

TEST(MonitorOptions, bad_flags_are_config_errors_naming_the_flag) {
  auto flag = [](std::vector<const char*> args) -> std::string {
    try {
      parse_args(std::move(args));
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "command line");
      return e.field();
    }
    return "(no error)";
  };
  EXPECT_EQ(flag({"--bogus"}), "--bogus");
  EXPECT_EQ(flag({"--duration"}), "--duration");
  EXPECT_EQ(flag({"--duration", "1s"}), "--duration");
  EXPECT_EQ(flag({"--duration", "0"}), "--duration");
  EXPECT_EQ(flag({"--topics", "currents,gyro"}), "--topics");
  EXPECT_EQ(flag({"--topics", "--plain"}), "--topics");
  EXPECT_EQ(flag({"--refresh", "1000"}), "--refresh");
  EXPECT_EQ(flag({"--domain", "1.5"}), "--domain");
}

}  // namespace
}  // namespace poise
