#pragma once
// The robot a recording was made with, for the tools that label it (poise-export, poise-plot):
// the robot description named by --robot, else by the poised configuration the recording's
// header names. Joint names (URDF) and the current channels' labels. Not RT.

#include <string>
#include <vector>

#include "rt/pipeline/recording_format.hpp"

namespace poise {

struct RecordingRobot {
  std::string robot_yaml;
  std::vector<std::string> joint_names;    // URDF names, description's order
  std::vector<std::string> joint_labels;   // short labels (LHY, ...)
  std::vector<std::string> channel_names;  // current-sense channels, the board's order
};

// robot_yaml_flag empty: the configuration in the header. ConfigError(recording, field,
// reason) when it cannot be found or does not match the recording.
RecordingRobot recording_robot(const std::string& recording, const rt::RecordingHeader& h,
                               const std::string& robot_yaml_flag);

}  // namespace poise
