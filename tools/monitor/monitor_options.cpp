#include "tools/monitor/monitor_options.hpp"

#include <algorithm>

#include "rt/config_error.hpp"
#include "tools/monitor/cli_number.hpp"

namespace poise {

const char* const kMonitorUsage =
    "usage: poise-monitor [--duration S] [--csv FILE] [--topics T...] [--domain N]\n"
    "                     [--dds-config FILE] [--prefix P] [--ros-ns NS] [--refresh HZ]\n"
    "                     [--plain] [--until-publisher-stops]\n"
    "topics: currents commands imu estimates state timing events status\n"
    "        ros_joint_states ros_imu ros_external_torque (default: all but ros_*)\n"
    "With no flags it subscribes on domain 0 with the DDS configuration poised finds:\n"
    "POISE_DDS_CONFIG, else (with CYCLONEDDS_URI set) Cyclone's own, else the shipped\n"
    "config/dds/loopback.xml; --dds-config names another file (docs/telemetry.md).\n";

MonitorOptions parse_monitor_options(int argc, const char* const* argv) {
  MonitorOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw ConfigError("command line", a, "needs a value");
      return argv[++i];
    };
    if (a == "--duration") {
      o.duration_s = cli::parse_double(a, value(), 0.001, 7.0 * 86400.0);
    } else if (a == "--csv") {
      o.csv_file = value();
      if (o.csv_file.empty()) throw ConfigError("command line", a, "needs a file name");
    } else if (a == "--topics") {
      // Everything up to the next flag; each argument may itself be a comma-separated list.
      bool any = false;
      while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) {
        std::string list = argv[++i];
        std::size_t start = 0;
        while (start <= list.size()) {
          const std::size_t comma = std::min(list.find(',', start), list.size());
          const std::string name = list.substr(start, comma - start);
          start = comma + 1;
          if (name.empty()) continue;
          const auto id = topic_from_short_name(name);
          if (!id) throw ConfigError("command line", a, "unknown topic '" + name + "'");
          if (std::find(o.topics.begin(), o.topics.end(), *id) == o.topics.end()) {
            o.topics.push_back(*id);
          }
          any = true;
        }
      }
      if (!any) throw ConfigError("command line", a, "needs at least one topic");
    } else if (a == "--domain") {
      o.domain_id = static_cast<uint32_t>(cli::parse_uint(a, value(), 0, 232));
      o.domain_set = true;
    } else if (a == "--dds-config") {
      o.dds_config = value();
    } else if (a == "--prefix") {
      o.prefix = value();
      if (o.prefix.empty()) throw ConfigError("command line", a, "must not be empty");
    } else if (a == "--ros-ns") {
      o.ros_ns = value();
      if (o.ros_ns.empty()) throw ConfigError("command line", a, "must not be empty");
    } else if (a == "--refresh") {
      o.refresh_hz = cli::parse_double(a, value(), 0.1, 60.0);
    } else if (a == "--plain") {
      o.plain = true;
    } else if (a == "--until-publisher-stops") {
      o.until_stop = true;
    } else if (a == "--help" || a == "-h") {
      o.help = true;
    } else {
      throw ConfigError("command line", a, "unknown flag");
    }
  }
  return o;
}

}  // namespace poise
