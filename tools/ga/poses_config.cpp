#include "tools/ga/poses_config.hpp"

#include <filesystem>
#include <set>

#include "drivers/sim/yaml_fields.hpp"
#include "estimators/model/robot_model.hpp"
#include "tools/ga/pagmo_optimiser.hpp"

namespace poise::ga {

PosesConfig load_poses_config(const std::string& path) {
  namespace y = sim::yaml;
  PosesConfig c;
  c.file = path;
  const YAML::Node root = y::load_file(path);
  const auto sim_path =
      std::filesystem::path(path).parent_path() / y::get<std::string>(root, "sim", path, "");
  c.sim = sim::load_sim_config(sim_path.string());
  y::opt(root, "settle_s", path, "", c.sim.settle_s);
  if (!(c.sim.settle_s >= 0.0)) throw ConfigError(path, "settle_s", "must be >= 0");

  y::opt(root, "algo", path, "", c.algo);
  if (c.algo != "thesis" && !parse_pagmo_algorithm(c.algo)) {
    throw ConfigError(path, "algo", "must be thesis, cmaes, sga, de or pso");
  }
  y::opt(root, "evals", path, "", c.evals);
  y::opt(root, "seed", path, "", c.seed);
  y::opt(root, "cmaes_sigma0", path, "", c.cmaes_sigma0);
  if (!(c.cmaes_sigma0 > 0.0 && c.cmaes_sigma0 <= 1.0)) {
    throw ConfigError(path, "cmaes_sigma0", "must be in (0, 1]");
  }
  y::opt(root, "cmaes_population", path, "", c.cmaes_population);
  if (c.cmaes_population < 5 || c.cmaes_population > 1000) {
    throw ConfigError(path, "cmaes_population", "must be in 5..1000 (pagmo's cmaes needs 5)");
  }

  if (const YAML::Node t = root["timeline"]) {
    y::opt(t, "react_s", path, "timeline", c.timeline.react_s);
    y::opt(t, "ramp_s", path, "timeline", c.timeline.ramp_s);
    y::opt(t, "hold_s", path, "timeline", c.timeline.hold_s);
  }
  if (const YAML::Node s = root["score"]) {
    y::opt(s, "window_s", path, "score", c.score.window_s);
    y::opt(s, "gyro_limit_radps", path, "score", c.score.gyro_limit_radps);
    y::opt(s, "current_ref_A", path, "score", c.score.current_ref_A);
    y::opt(s, "current_weight", path, "score", c.score.current_weight);
  }
  y::require_positive(c.timeline.ramp_s, path, "timeline.ramp_s");
  y::require_positive(c.score.window_s, path, "score.window_s");
  y::require_positive(c.score.gyro_limit_radps, path, "score.gyro_limit_radps");
  y::require_positive(c.score.current_ref_A, path, "score.current_ref_A");
  if (!(c.timeline.react_s >= 0.0)) throw ConfigError(path, "timeline.react_s", "must be >= 0");
  if (!(c.timeline.hold_s > c.timeline.react_s + c.timeline.ramp_s) ||
      !(c.timeline.hold_s > c.score.window_s)) {
    throw ConfigError(path, "timeline.hold_s", "must exceed react_s + ramp_s and score.window_s");
  }
  if (!(c.score.current_weight >= 0.0)) {
    throw ConfigError(path, "score.current_weight", "must be >= 0");
  }

  const YAML::Node joints = root["joints"];
  if (!joints || !joints.IsMap() || joints.size() == 0) {
    throw ConfigError(path, "joints", "must map joint names to [lower, upper] in rad");
  }
  for (const auto& kv : joints) {
    const auto name = y::as<std::string>(kv.first, path, "joints");
    const std::string field = "joints." + name;
    const auto bounds = y::as<std::vector<double>>(kv.second, path, field);
    if (bounds.size() != 2 || !(bounds[0] < bounds[1])) {
      throw ConfigError(path, field, "must be [lower, upper] with lower < upper");
    }
    const int index = c.sim.robot.joint_index(name);
    if (index < 0) throw ConfigError(path, field, "is not a joint of " + c.sim.robot.file);
    const double q0 = c.sim.robot.standing_q_rad[static_cast<std::size_t>(index)];
    if (q0 < bounds[0] || q0 > bounds[1]) {
      throw ConfigError(path, field, "must contain the standing angle " + std::to_string(q0));
    }
    c.joints.push_back({name, index, bounds[0], bounds[1]});
  }

  // The policy reads the same robot YAML as the sim; its loader is the one poised uses.
  c.base_table_path = (std::filesystem::path(path).parent_path() /
                       y::get<std::string>(root, "base_table", path, ""))
                          .lexically_normal()
                          .string();
  c.policy_joints = policy::load_policy_joints(c.sim.robot.file);
  {
    const model::RobotModel robot = model::load_robot_model(c.sim.robot.file);
    c.base_table = policy::load_pose_table(c.base_table_path, c.policy_joints, &robot);
  }
  for (const PoseJoint& j : c.joints) {
    const int i = c.policy_joints.index(j.name);
    if (i < 0) throw ConfigError(path, "joints." + j.name, "is not a joint of the policy");
    const double q_policy = c.policy_joints.standing_rad[static_cast<std::size_t>(i)];
    const double q_sim = c.sim.robot.standing_q_rad[static_cast<std::size_t>(j.index)];
    if (q_policy != q_sim) {
      throw ConfigError(path, "joints." + j.name, "the policy's and the sim's standing differ");
    }
  }

  const YAML::Node cells = root["cells"];
  if (!cells || !cells.IsSequence() || cells.size() == 0) {
    throw ConfigError(path, "cells", "must be a list of {group, direction, magnitude, push}");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string field = "cells[" + std::to_string(i) + "]";
    PoseCell cell;
    cell.entry.group = y::get<std::string>(cells[i], "group", path, field);
    cell.entry.direction = y::get<std::string>(cells[i], "direction", path, field);
    cell.entry.magnitude = y::get<std::string>(cells[i], "magnitude", path, field);
    cell.name = cell.entry.name();
    cell.push = y::get<std::string>(cells[i], "push", path, field);
    if (!names.insert(cell.name).second) throw ConfigError(path, field, cell.name + " is repeated");
    try {
      cell.spec = sim::parse_push_spec(cell.push);
      if (!c.sim.regions[static_cast<std::size_t>(cell.spec.region - 1)].defined) {
        throw ConfigError(path, field + ".push", "region not defined in " + c.sim.file);
      }
      sim::check_push_in_run(cell.spec, cell.spec.t_s + c.timeline.hold_s);
    } catch (const ConfigError& e) {
      throw ConfigError(path, field + ".push", e.reason());
    }
    check_table_entry(cell.entry, cell.spec, c.sim, c.base_table, path, field);
    c.cells.push_back(std::move(cell));
  }
  return c;
}

}  // namespace poise::ga
