#include "tools/ga/poses_config.hpp"

#include <set>

#include "estimators/model/robot_model.hpp"
#include "rt/yaml_fields.hpp"
#include "tools/ga/pagmo_optimiser.hpp"

namespace poise::ga {

PosesConfig load_poses_config(const std::string& path) {
  PosesConfig c;
  c.file = path;
  const yaml::Fields root = yaml::Fields::load(path);
  // A misspelt key must not silently leave its default (an unknown mirror_legs once ran the
  // asymmetric problem without a word).
  root.known({"sim", "settle_s", "algo", "evals", "seed", "cmaes_sigma0", "cmaes_population",
              "cmaes_initial_sample", "base_table", "timeline", "score", "mirror_legs", "joints",
              "cells"});
  c.sim = sim::load_sim_config(root.file_path("sim"));
  root.opt("settle_s", c.sim.settle_s);
  if (!(c.sim.settle_s >= 0.0)) root.fail("settle_s", "must be >= 0");

  root.opt("algo", c.algo);
  if (c.algo != "thesis" && !parse_pagmo_algorithm(c.algo)) {
    root.fail("algo", "must be thesis, cmaes, sga, de or pso");
  }
  root.opt("evals", c.evals);
  root.opt("seed", c.seed);
  root.opt("cmaes_sigma0", c.cmaes_sigma0);
  if (!(c.cmaes_sigma0 > 0.0 && c.cmaes_sigma0 <= 1.0)) {
    root.fail("cmaes_sigma0", "must be in (0, 1]");
  }
  c.cmaes_population = root.integer<std::size_t>("cmaes_population", 5, 1000, c.cmaes_population);
  c.cmaes_initial_sample =
      root.integer<std::size_t>("cmaes_initial_sample", 0, 100000, c.cmaes_initial_sample);

  const yaml::Fields t = root.at("timeline");
  t.known({"react_s", "ramp_s", "hold_s"});
  t.opt("react_s", c.timeline.react_s);
  t.opt("ramp_s", c.timeline.ramp_s);
  t.opt("hold_s", c.timeline.hold_s);
  const yaml::Fields s = root.at("score");
  s.known({"window_s", "gyro_limit_radps", "current_ref_A", "current_weight"});
  s.opt("window_s", c.score.window_s);
  s.opt("gyro_limit_radps", c.score.gyro_limit_radps);
  s.opt("current_ref_A", c.score.current_ref_A);
  s.opt("current_weight", c.score.current_weight);
  if (!(c.timeline.ramp_s > 0)) t.fail("ramp_s", "must be positive");
  if (!(c.score.window_s > 0)) s.fail("window_s", "must be positive");
  if (!(c.score.gyro_limit_radps > 0)) s.fail("gyro_limit_radps", "must be positive");
  if (!(c.score.current_ref_A > 0)) s.fail("current_ref_A", "must be positive");
  if (!(c.timeline.react_s >= 0.0)) t.fail("react_s", "must be >= 0");
  if (!(c.timeline.hold_s > c.timeline.react_s + c.timeline.ramp_s) ||
      !(c.timeline.hold_s > c.score.window_s)) {
    t.fail("hold_s", "must exceed react_s + ramp_s and score.window_s");
  }
  if (!(c.score.current_weight >= 0.0)) s.fail("current_weight", "must be >= 0");

  const yaml::Fields joints = root.at("joints");
  if (!joints.node().IsMap() || joints.node().size() == 0) {
    joints.fail("", "must map joint names to [lower, upper] in rad");
  }
  joints.each([&](const std::string& name, const yaml::Fields& j) {
    const auto bounds = j.value<std::vector<double>>();
    if (bounds.size() != 2 || !(bounds[0] < bounds[1])) {
      j.fail("", "must be [lower, upper] with lower < upper");
    }
    const int index = c.sim.robot.joint_index(name);
    if (index < 0) j.fail("", "is not a joint of " + c.sim.robot.file);
    const double q0 = c.sim.robot.standing_q_rad[static_cast<std::size_t>(index)];
    if (q0 < bounds[0] || q0 > bounds[1]) {
      j.fail("", "must contain the standing angle " + std::to_string(q0));
    }
    c.joints.push_back({name, index, bounds[0], bounds[1]});
  });

  // The policy reads the same robot YAML as the sim; its loader is the one poised uses.
  c.base_table_path = root.file_path("base_table");
  c.policy_joints = policy::load_policy_joints(c.sim.robot.file);
  // mirror_legs: optimise the left leg only; the right leg follows it mirrored (symmetric
  // poses, both soles moving alike: what the table's sagittal entries are).
  bool mirror_legs = false;
  root.opt("mirror_legs", mirror_legs);
  if (mirror_legs) {
    std::set<std::string> listed;
    for (const PoseJoint& j : c.joints) listed.insert(j.name);
    for (PoseJoint& j : c.joints) {
      if (j.name.rfind("l_", 0) != 0) {
        joints.fail(j.name, "with mirror_legs only left-leg joints (l_*) are optimised");
      }
      const int pi = c.policy_joints.index(j.name);
      if (pi < 0) joints.fail(j.name, "is not a joint of the policy");
      const std::string& twin = c.policy_joints.names[static_cast<std::size_t>(
          c.policy_joints.mirror[static_cast<std::size_t>(pi)])];
      if (listed.count(twin) != 0) joints.fail(twin, "follows " + j.name + " (mirror_legs)");
      j.mirror_index = c.sim.robot.joint_index(twin);
      if (j.mirror_index < 0) joints.fail(j.name, "its twin " + twin + " is not a sim joint");
      j.mirror_sign = c.policy_joints.mirror_sign[static_cast<std::size_t>(pi)];
    }
  }
  {
    const model::RobotModel robot = model::load_robot_model(c.sim.robot.file);
    c.base_table = policy::load_pose_table(c.base_table_path, c.policy_joints, &robot);
  }
  for (const PoseJoint& j : c.joints) {
    const int i = c.policy_joints.index(j.name);
    if (i < 0) joints.fail(j.name, "is not a joint of the policy");
    const double q_policy = c.policy_joints.standing_rad[static_cast<std::size_t>(i)];
    const double q_sim = c.sim.robot.standing_q_rad[static_cast<std::size_t>(j.index)];
    if (q_policy != q_sim) joints.fail(j.name, "the policy's and the sim's standing differ");
  }

  const yaml::Fields cells = root.at("cells");
  if (!cells.node().IsSequence() || cells.size() == 0) {
    cells.fail("", "must be a list of {group, direction, magnitude, push}");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const yaml::Fields f = cells[i];
    f.known({"group", "direction", "magnitude", "push"});
    PoseCell cell;
    cell.entry.group = f.get<std::string>("group");
    cell.entry.direction = f.get<std::string>("direction");
    cell.entry.magnitude = f.get<std::string>("magnitude");
    cell.name = cell.entry.name();
    cell.push = f.get<std::string>("push");
    if (!names.insert(cell.name).second) f.fail("", cell.name + " is repeated");
    try {
      cell.spec = sim::parse_push_spec(cell.push);
      if (!c.sim.regions[static_cast<std::size_t>(cell.spec.region - 1)].defined) {
        f.fail("push", "region not defined in " + c.sim.file);
      }
      sim::check_push_in_run(cell.spec, cell.spec.t_s + c.timeline.hold_s);
    } catch (const ConfigError& e) {
      f.fail("push", e.reason());
    }
    check_table_entry(cell.entry, cell.spec, c.sim, c.base_table, path, f.path());
    c.cells.push_back(std::move(cell));
  }
  return c;
}

}  // namespace poise::ga
