#pragma once
// poise-monitor's command line.
//   poise-monitor [--duration S] [--csv FILE] [--topics T...] [--domain N]
//                 [--dds-config FILE] [--prefix P] [--ros-ns NS] [--refresh HZ] [--plain]
//                 [--until-publisher-stops] [--labels FILE --recording NAME]
// --topics takes short names (currents commands imu estimates state timing events status
// ros_joint_states ros_imu ros_external_torque), space- or comma-separated.

#include <cstdint>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_topics.hpp"

namespace poise {

struct MonitorOptions {
  double duration_s = 0.0;      // 0: until interrupted
  std::string csv_file;         // empty: no recording
  std::vector<TopicId> topics;  // empty: every native topic
  bool domain_set = false;
  uint32_t domain_id = 0;
  std::string dds_config;
  std::string prefix = "poise";
  std::string ros_ns = "poise";
  double refresh_hz = 4.0;
  bool plain = false;       // no screen redraws even on a terminal
  bool until_stop = false;  // exit once the publisher's final status arrives
  std::string labels_file;  // non-empty: labels typed on stdin go to this file (live_labels.hpp)
  std::string recording;    // the recording they label (poised --record NAME)
  bool help = false;
};

// Throws ConfigError("command line", flag, reason) on a bad flag.
MonitorOptions parse_monitor_options(int argc, const char* const* argv);

extern const char* const kMonitorUsage;

}  // namespace poise
