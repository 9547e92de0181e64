#include "ipc/telemetry/telemetry_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>

#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise {
namespace {

// A string that must not be empty when given.
void read_name(const yaml::Fields& f, const char* key, std::string& out) {
  f.opt(key, out);
  if (out.empty()) f.fail(key, "must not be empty");
}

// DDS topic names may hold letters, digits, '_' and '/'; keep the prefix to that.
void check_name(const std::string& s, const std::string& file, const std::string& field) {
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok) throw ConfigError(file, field, "only letters, digits, '_' and '/' allowed");
  }
  if (s.front() == '/' || s.back() == '/') {
    throw ConfigError(file, field, "must not start or end with '/'");
  }
}

constexpr uint32_t kMaxDecimation = 1000000;
// RTPS port arithmetic (7400 + 250 * domain) leaves room for domain ids up to 232.
constexpr uint32_t kMaxDomainId = 232;

}  // namespace

TelemetryConfig parse_telemetry_config(const YAML::Node& node, const std::string& file,
                                       const std::string& base_dir) {
  TelemetryConfig c;
  if (!node || node.IsNull()) return c;
  const yaml::Fields t(node, file, "telemetry");
  t.known({"enabled", "domain_id", "dds_config", "topic_prefix", "decimation", "event_history",
           "poll_period_us", "status_period_ms", "max_batch", "wait_for_readers_ms", "ros2"});
  t.opt("enabled", c.enabled);
  c.domain_id = t.integer<uint32_t>("domain_id", 0, kMaxDomainId, c.domain_id);
  t.opt("dds_config", c.dds_config);
  if (!c.dds_config.empty()) {
    std::filesystem::path dds(c.dds_config);
    if (dds.is_relative() && !base_dir.empty()) dds = std::filesystem::path(base_dir) / dds;
    if (!std::filesystem::is_regular_file(dds)) {
      t.fail("dds_config", "no such file: " + dds.string());
    }
    c.dds_config = dds.string();
  }
  read_name(t, "topic_prefix", c.topic_prefix);
  check_name(c.topic_prefix, file, t.field("topic_prefix"));
  c.event_history = t.integer<uint32_t>("event_history", 1, 100000, c.event_history);
  c.poll_period_us = t.integer<uint32_t>("poll_period_us", 50, 1000000, c.poll_period_us);
  c.status_period_ms = t.integer<uint32_t>("status_period_ms", 10, 3600000, c.status_period_ms);
  c.max_batch = t.integer<uint32_t>("max_batch", 1, 1000000, c.max_batch);
  c.wait_for_readers_ms =
      t.integer<uint32_t>("wait_for_readers_ms", 0, 600000, c.wait_for_readers_ms);

  if (const yaml::Fields d = t.at("decimation"); d.defined()) {
    d.known({"currents", "commands", "imu", "estimates", "state", "timing"});
    auto& n = c.decimation;
    n.currents = d.integer<uint32_t>("currents", 0, kMaxDecimation, n.currents);
    n.commands = d.integer<uint32_t>("commands", 0, kMaxDecimation, n.commands);
    n.imu = d.integer<uint32_t>("imu", 0, kMaxDecimation, n.imu);
    n.estimates = d.integer<uint32_t>("estimates", 0, kMaxDecimation, n.estimates);
    n.state = d.integer<uint32_t>("state", 0, kMaxDecimation, n.state);
    n.timing = d.integer<uint32_t>("timing", 0, kMaxDecimation, n.timing);
  }
  if (const yaml::Fields r = t.at("ros2"); r.defined()) {
    r.known({"enabled", "namespace", "imu_frame_id", "joint_states", "imu", "external_torque"});
    r.opt("enabled", c.ros2.enabled);
    read_name(r, "namespace", c.ros2.ns);
    check_name(c.ros2.ns, file, r.field("namespace"));
    r.opt("imu_frame_id", c.ros2.imu_frame_id);
    c.ros2.joint_states =
        r.integer<uint32_t>("joint_states", 0, kMaxDecimation, c.ros2.joint_states);
    c.ros2.imu = r.integer<uint32_t>("imu", 0, kMaxDecimation, c.ros2.imu);
    c.ros2.external_torque =
        r.integer<uint32_t>("external_torque", 0, kMaxDecimation, c.ros2.external_torque);
  }
  return c;
}

TelemetryConfig load_telemetry_config(const std::string& file) {
  const YAML::Node root = yaml::load_file(file);
  const std::string base = std::filesystem::path(file).parent_path().string();
  if (root.IsMap() && root["telemetry"])
    return parse_telemetry_config(root["telemetry"], file, base);
  return parse_telemetry_config(root, file, base);
}

std::string shipped_dds_config() {
  namespace fs = std::filesystem;
  std::error_code ec;
  // Installed (deploy/install_deploy.cmake.in): <prefix>/bin/<tool> with the configuration in
  // <prefix>/etc/poise, or in /etc/poise when the prefix is /usr (the Debian package).
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path prefix = exe.parent_path().parent_path();
    const fs::path installed = prefix == "/usr" ? fs::path("/etc/poise/dds/loopback.xml")
                                                : prefix / "etc/poise/dds/loopback.xml";
    if (fs::is_regular_file(installed, ec)) return installed.string();
  }
  // A build tree: the source tree's config.
  const fs::path source = fs::path(POISE_SHIPPED_CONFIG_DIR) / "dds/loopback.xml";
  if (fs::is_regular_file(source, ec)) return source.string();
  return "";
}

std::string effective_dds_config(const std::string& configured) {
  const char* env = std::getenv("POISE_DDS_CONFIG");
  if (env != nullptr && env[0] != '\0') return env;
  if (!configured.empty()) return configured;
  // Whoever set CYCLONEDDS_URI chose Cyclone's own configuration mechanism: leave it to it.
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && uri[0] != '\0') return "";
  return shipped_dds_config();
}

}  // namespace poise
