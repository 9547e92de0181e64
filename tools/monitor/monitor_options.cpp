#include "tools/monitor/monitor_options.hpp"

#include <algorithm>

#include "rt/config_error.hpp"
#include "rt/cli_args.hpp"

namespace poise {

const char* const kMonitorUsage =
    "usage: poise-monitor [--duration S] [--csv FILE] [--topics T...] [--domain N]\n"
    "                     [--dds-config FILE] [--prefix P] [--ros-ns NS] [--refresh HZ]\n"
    "                     [--plain] [--until-publisher-stops]\n"
    "                     [--labels FILE --recording NAME]\n"
    "topics: currents commands imu estimates state timing events status\n"
    "        ros_joint_states ros_imu ros_external_torque (default: all but ros_*)\n"
    "With no flags it subscribes on domain 0 with the DDS configuration poised finds:\n"
    "POISE_DDS_CONFIG, else (with CYCLONEDDS_URI set) Cyclone's own, else the shipped\n"
    "config/dds/loopback.xml; --dds-config names another file (docs/telemetry.md).\n"
    "--labels FILE --recording NAME: while poised records NAME (poised --record NAME), each\n"
    "line typed on stdin, 'REGION FROM [N_M]' (e.g. 'R1 front 5', 'R9 left'), adds a push\n"
    "to FILE, the labels file poise-train --labels reads, stamped with the loop time of the\n"
    "latest sample received: type the line, press Enter as you push. 'undo' drops the\n"
    "last label typed. FILE's existing labels are kept (docs/robot-setup.md).\n";

MonitorOptions parse_monitor_options(int argc, const char* const* argv) {
  const CliArgs a(argc, argv,
                  {.valued = {"--duration", "--csv", "--domain", "--dds-config", "--prefix",
                              "--ros-ns", "--refresh", "--labels", "--recording"},
                   .switches = {"--plain", "--until-publisher-stops"},
                   .lists = {"--topics"}});
  MonitorOptions o;
  o.help = a.help();
  o.duration_s = a.real("--duration", o.duration_s, 0.001, 7.0 * 86400.0);
  o.csv_file = a.str("--csv", o.csv_file);
  if (a.has("--csv") && o.csv_file.empty()) {
    throw ConfigError("command line", "--csv", "needs a file name");
  }
  // Each --topics argument may itself be a comma-separated list.
  for (const std::string& name : a.list("--topics")) {
    const auto id = topic_from_short_name(name);
    if (!id) throw ConfigError("command line", "--topics", "unknown topic '" + name + "'");
    if (std::find(o.topics.begin(), o.topics.end(), *id) == o.topics.end()) {
      o.topics.push_back(*id);
    }
  }
  if (a.has("--topics") && o.topics.empty()) {
    throw ConfigError("command line", "--topics", "needs at least one topic");
  }
  o.domain_set = a.has("--domain");
  o.domain_id = static_cast<uint32_t>(a.integer("--domain", o.domain_id, 0, 232));
  o.dds_config = a.str("--dds-config", o.dds_config);
  for (const char* flag : {"--prefix", "--ros-ns"}) {
    if (a.has(flag) && a.str(flag, "").empty()) {
      throw ConfigError("command line", flag, "must not be empty");
    }
  }
  o.prefix = a.str("--prefix", o.prefix);
  o.ros_ns = a.str("--ros-ns", o.ros_ns);
  o.refresh_hz = a.real("--refresh", o.refresh_hz, 0.1, 60.0);
  o.plain = a.has("--plain");
  o.until_stop = a.has("--until-publisher-stops");
  o.labels_file = a.str("--labels", "");
  o.recording = a.str("--recording", "");
  if (a.has("--labels") && o.labels_file.empty()) {
    throw ConfigError("command line", "--labels", "needs a file name");
  }
  if (a.has("--labels") != a.has("--recording") || (a.has("--recording") && o.recording.empty())) {
    throw ConfigError("command line", a.has("--labels") ? "--recording" : "--labels",
                      "--labels FILE and --recording NAME go together (the recording the "
                      "labels are for)");
  }
  return o;
}

}  // namespace poise
