#pragma once
// A poised recording as ROS 2 messages: the schemas (ros2msg definitions, the way rosbag2
// stores them in MCAP) and the CDR serialisation of each cycle's messages. Topics:
//   /poise/joint_states  sensor_msgs/msg/JointState  URDF names, commanded angle
//                                                    (measured angle and current in
//                                                    /poise/joint_feedback where the driver has it)
//   /poise/imu           sensor_msgs/msg/Imu         orientation from the estimator's tilt
//   /poise/currents      poise_msgs/msg/Currents     the current-sense board
//   /poise/estimate      poise_msgs/msg/Estimate     what the estimator made of it
//   /poise/policy        poise_msgs/msg/Policy       the policy's state and verdicts
//   /poise/events        poise_msgs/msg/Event        push onset, classification, transitions,
//                                                    safe mode (TelemetryFill's events)
// Not RT.

#include <cstdint>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_event.hpp"
#include "rt/pipeline/cycle_record.hpp"

namespace poise::mcap {

struct Ros2Names {
  std::vector<std::string> joint_names;    // URDF joint names, description's order
  std::vector<std::string> channel_names;  // current-sense channels
  std::string imu_frame_id = "imu_link";
};

struct Ros2Schema {
  const char* topic;
  const char* type;        // e.g. "sensor_msgs/msg/JointState"
  std::string definition;  // ros2msg: the message, then each dependency after a "MSG:" line
};

enum Ros2Topic : int {
  kJointStates = 0,
  kJointFeedback,
  kImu,
  kCurrents,
  kEstimate,
  kPolicy,
  kEvents,
  kRos2TopicCount
};

const Ros2Schema& ros2_schema(Ros2Topic topic);

// Header stamps and MCAP log times: the recording's loop time, nanoseconds.
std::vector<uint8_t> joint_states_cdr(const rt::CycleRecord& r, const Ros2Names& n);
std::vector<uint8_t> joint_feedback_cdr(const rt::CycleRecord& r, const Ros2Names& n);
std::vector<uint8_t> imu_cdr(const rt::CycleRecord& r, const Ros2Names& n);
std::vector<uint8_t> currents_cdr(const rt::CycleRecord& r, const Ros2Names& n);
std::vector<uint8_t> estimate_cdr(const rt::CycleRecord& r, const Ros2Names& n);
std::vector<uint8_t> policy_cdr(const rt::CycleRecord& r);
std::vector<uint8_t> event_cdr(const TelemetryEvent& e);

}  // namespace poise::mcap
