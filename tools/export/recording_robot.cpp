#include "tools/export/recording_robot.hpp"

#include <cstring>

#include "estimators/model/robot_model.hpp"
#include "rt/config_error.hpp"
#include "rt/poised/poised_config.hpp"

namespace poise {

RecordingRobot recording_robot(const std::string& recording, const rt::RecordingHeader& h,
                               const std::string& robot_yaml_flag) {
  RecordingRobot r;
  r.robot_yaml = robot_yaml_flag;
  if (r.robot_yaml.empty()) {
    const std::string config(h.config, strnlen(h.config, sizeof h.config));
    if (config.empty()) {
      throw ConfigError(recording, "config", "the recording names no configuration; give --robot");
    }
    try {
      r.robot_yaml = load_poised_config(config).robot;
    } catch (const ConfigError& e) {
      throw ConfigError(
          recording, "config",
          "cannot read the configuration it names (" + std::string(e.what()) + "); give --robot");
    }
  }
  const model::RobotModel m = model::load_robot_model(r.robot_yaml);
  for (const auto& j : m.joints) {
    r.joint_names.push_back(j.name);
    r.joint_labels.push_back(j.short_name);
  }
  for (const auto& c : m.current_channels) r.channel_names.push_back(m.joints[c.joint].short_name);
  if (h.n_joints != r.joint_names.size()) {
    throw ConfigError(recording, "n_joints",
                      "recorded " + std::to_string(h.n_joints) + " joints, " + r.robot_yaml +
                          " has " + std::to_string(r.joint_names.size()));
  }
  return r;
}

}  // namespace poise
