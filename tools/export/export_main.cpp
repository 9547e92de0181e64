// poise-export: a poised recording (poised --record) as an MCAP file with ROS 2 message
// schemas (ros2msg, CDR), which Foxglove and PlotJuggler open as they open a ROS 2 bag.

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/pipeline/recording_format.hpp"
#include "rt/poised/telemetry_fill.hpp"
#include "tools/export/mcap_writer.hpp"
#include "tools/export/recording_robot.hpp"
#include "tools/export/ros2_export.hpp"

namespace {

constexpr const char* kHelp = R"(usage: poise-export RUN.rec --mcap RUN.mcap [--robot ROBOT.yaml]
Writes a poised recording (poised --record) as MCAP with ROS 2 message schemas (ros2msg,
CDR), one message per cycle on each of
  /poise/joint_states    sensor_msgs/msg/JointState  commanded angle, URDF joint names
  /poise/joint_feedback  sensor_msgs/msg/JointState  measured angle, effort = motor current
                                                     (cycles where the driver measured them)
  /poise/imu             sensor_msgs/msg/Imu         orientation from the estimator's tilt
  /poise/currents        poise_msgs/msg/Currents     counts, A, A over standing, per channel
  /poise/estimate        poise_msgs/msg/Estimate     the estimator's output
  /poise/policy          poise_msgs/msg/Policy       state, transition reason, push height
and one on /poise/events (poise_msgs/msg/Event) per push onset, classification, policy
transition and safe-mode change. Log times are the recording's loop time.
  --robot FILE   robot description YAML for the joint and channel names (default: the one
                 named by the poised configuration the recording was made with)
Prints one JSON line: cycles read, messages written per topic. Exit 0; 2 on a bad argument
or a file that is not a recording (message names file and reason).
)";

int run(int argc, char** argv) {
  // The recording is the one argument that is not a flag or a flag's value.
  const poise::CliArgs args(argc, argv, {.valued = {"--mcap", "--robot"}, .positionals = true});
  if (args.positionals().size() > 1) {
    throw poise::ConfigError("command line", args.positionals()[1], "a second recording");
  }
  const std::string input = args.positionals().empty() ? "" : args.positionals()[0];
  if (args.help()) {
    std::cout << kHelp;
    return poise::kExitOk;
  }
  if (input.empty()) throw poise::ConfigError("command line", "RUN.rec", "no recording given");
  const std::string out = args.required("--mcap");

  const poise::rt::Recording rec = poise::rt::read_recording(input);
  const poise::RecordingRobot robot =
      poise::recording_robot(input, rec.header, args.str("--robot", ""));
  poise::mcap::Ros2Names names;
  names.joint_names = robot.joint_names;
  names.channel_names = robot.channel_names;

  using namespace poise::mcap;
  McapWriter w(out, "ros2", "poise-export");
  std::array<uint16_t, kRos2TopicCount> channel{};
  for (int t = 0; t < kRos2TopicCount; ++t) {
    const Ros2Schema& s = ros2_schema(static_cast<Ros2Topic>(t));
    channel[t] = w.add_channel(w.add_schema(s.type, "ros2msg", s.definition), s.topic, "cdr");
  }
  // MCAP times are unsigned: a recording whose loop time starts below 0 is shifted to 0.
  const int64_t t0 = rec.cycles.empty() ? 0 : std::min<int64_t>(0, rec.cycles.front().t_ns);
  std::array<uint32_t, kRos2TopicCount> seq{};
  std::array<uint64_t, kRos2TopicCount> count{};
  auto write = [&](Ros2Topic t, int64_t t_ns, const std::vector<uint8_t>& data) {
    const auto time = static_cast<uint64_t>(t_ns - t0);
    w.write_message(channel[t], seq[t]++, time, time, data);
    ++count[t];
  };
  poise::TelemetryFill fill;
  std::array<poise::TelemetryEvent, poise::TelemetryFill::kMaxEvents> events{};
  for (const poise::rt::CycleRecord& r : rec.cycles) {
    write(kJointStates, r.t_ns, joint_states_cdr(r, names));
    if (r.in.joints.flags == 0 && r.in.joints.n_joints > 0) {
      write(kJointFeedback, r.t_ns, joint_feedback_cdr(r, names));
    }
    write(kImu, r.t_ns, imu_cdr(r, names));
    write(kCurrents, r.t_ns, currents_cdr(r, names));
    write(kEstimate, r.t_ns, estimate_cdr(r, names));
    write(kPolicy, r.t_ns, policy_cdr(r));
    const int n = fill.events(r, events);
    for (int k = 0; k < n; ++k)
      write(kEvents, r.t_ns, event_cdr(events[static_cast<std::size_t>(k)]));
  }
  w.close();

  nlohmann::json j;
  j["recording"] = input;
  j["mcap"] = out;
  j["cycles"] = rec.cycles.size();
  j["messages"] = w.messages_written();
  for (int t = 0; t < kRos2TopicCount; ++t) {
    j["topics"][ros2_schema(static_cast<Ros2Topic>(t)).topic] = count[t];
  }
  std::cout << j.dump() << "\n";
  return poise::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return poise::run_program("poise-export", run, argc, argv); }
