#include "tools/ga/render_command.hpp"

#include <filesystem>
#include <iostream>
#include <set>

#include "estimators/model/robot_model.hpp"
#include "policy/balance/pose_table.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/ga/png_file.hpp"
#include "tools/ga/policy_table_entry.hpp"
#include "tools/ga/pose_picture.hpp"
#include "tools/ga/poses_config.hpp"

namespace poise::ga {

namespace {

constexpr const char* kWhere = "command line";

}  // namespace

std::string render_usage() {
  return "usage: poise-ga render --config FILE --poses TABLE.yaml --out DIR [--entries a,b,...] "
         "[--width W] [--height H]\n";
}

RenderOptions parse_render_options(const std::vector<std::string>& args) {
  const CliArgs a(args, {.valued = {"--config", "--poses", "--out", "--width", "--height",
                                    "--entries"}});
  RenderOptions o;
  if (a.help()) {
    o.help = true;
    return o;
  }
  o.config_path = a.required("--config");
  o.poses_path = a.required("--poses");
  o.out_dir = a.required("--out");
  o.view_width = static_cast<int>(a.integer("--width", o.view_width, 16, 2048));
  o.view_height = static_cast<int>(a.integer("--height", o.view_height, 16, 2048));
  o.entries = a.list("--entries");
  return o;
}

int run_render(const RenderOptions& o) {
  const PosesConfig cfg = load_poses_config(o.config_path);
  const policy::PolicyJoints& pj = cfg.policy_joints;
  const model::RobotModel robot_model = model::load_robot_model(cfg.sim.robot.file);
  const policy::PoseTable table = policy::load_pose_table(o.poses_path, pj, &robot_model);

  std::vector<TableEntry> entries;
  const std::set<std::string> wanted(o.entries.begin(), o.entries.end());
  std::set<std::string> known;
  for (const TableEntry& e : all_table_entries()) {
    known.insert(e.name());
    if (wanted.empty() || wanted.count(e.name())) entries.push_back(e);
  }
  for (const std::string& w : wanted) {
    if (!known.count(w)) throw ConfigError(kWhere, "--entries", "no table entry '" + w + "'");
  }
  std::filesystem::create_directories(o.out_dir);

  PosePicture picture(cfg.sim, PosePictureConfig{o.view_width, o.view_height, cfg.timeline});
  const sim::RobotYaml& robot = cfg.sim.robot;
  const auto write = [&](const std::string& name, const std::vector<double>& q) {
    const PoseCell* cell = nullptr;
    for (const PoseCell& c : cfg.cells) {
      if (c.name == name) cell = &c;
    }
    const std::string path = (std::filesystem::path(o.out_dir) / (name + ".png")).string();
    write_png(path, picture.render(q, name, cell ? &cell->spec : nullptr));
    std::cout << "  " << path << (picture.fallen() ? " (fallen)" : "") << "\n";
  };
  std::cout << "poise-ga render: " << entries.size() + 1 << " picture(s), OpenGL renderer "
            << picture.gl_renderer() << "\n";
  write("standing", robot.standing_q_rad);
  for (const TableEntry& e : entries) {
    const policy::JointVec& dq = table_entry(table, e);
    std::vector<double> q = robot.standing_q_rad;
    for (int i = 0; i < pj.nq; ++i) {
      const int j = robot.joint_index(pj.names[static_cast<std::size_t>(i)]);
      if (j < 0)
        throw ConfigError(o.poses_path, pj.names[static_cast<std::size_t>(i)],
                          "is not a joint of the simulated robot");
      q[static_cast<std::size_t>(j)] += dq[static_cast<std::size_t>(i)];
    }
    write(e.name(), q);
  }
  return kExitOk;
}

}  // namespace poise::ga
