#include "tools/ga/steps_config.hpp"

#include <cmath>

#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::ga {

StepsConfig load_steps_config(const std::string& path) {
  StepsConfig c;
  c.file = path;
  const yaml::Fields root = yaml::Fields::load(path);
  root.known({"sim",
              "estimator",
              "policy",
              "sway_preload_rad",
              "settle_s",
              "evals",
              "seed",
              "cmaes_sigma0",
              "cmaes_population",
              "cmaes_initial_sample",
              "trigger_radps",
              "early_radps",
              "trigger_window_s",
              "after_s",
              "end_weight",
              "end_apart_m",
              "end_tilt_deg",
              "swing_weight",
              "swing_fraction",
              "swing_min_deg",
              "closed_loop",
              "score",
              "timing",
              "joints",
              "answers",
              "lunge_front",
              "lunge_behind"});  // the last two: YAML anchors for `start`
  c.sim = sim::load_sim_config(root.file_path("sim"));
  root.opt("settle_s", c.sim.settle_s);
  if (!(c.sim.settle_s >= 0.0)) root.fail("settle_s", "must be >= 0");
  root.opt("closed_loop", c.s.closed_loop);
  // Open loop only the gyro's axes and sign are read; closed loop the estimator runs, trained.
  c.est = est::load_estimator_config(root.file_path("estimator"), c.s.closed_loop);
  c.policy = policy::load_policy_config(root.file_path("policy"));
  // The stance the answers are found in: the step answers play on the sway preload (the shipped
  // poise.yaml stands without it; docs/policy.md, "The sway preload").
  c.policy.stance.sway_preload_rad =
      root.number("sway_preload_rad", 0.0, 0.05, c.policy.stance.sway_preload_rad);
  c.pj = policy::load_policy_joints(c.sim.robot.file);
  root.opt("evals", c.evals);
  root.opt("seed", c.seed);
  c.cmaes_sigma0 = root.number("cmaes_sigma0", 1e-3, 1.0, c.cmaes_sigma0);
  c.cmaes_population = root.integer<std::size_t>("cmaes_population", 5, 1000, c.cmaes_population);
  c.cmaes_initial_sample =
      root.integer<std::size_t>("cmaes_initial_sample", 0, 100000, c.cmaes_initial_sample);
  c.s.trigger_radps = root.positive("trigger_radps");
  c.s.early_radps = root.number("early_radps", 0.0, c.s.trigger_radps);
  c.s.trigger_window_s = root.positive("trigger_window_s");
  c.s.after_s = root.positive("after_s", c.s.after_s);
  c.s.end_weight = root.number("end_weight", 0.0, 0.89, c.s.end_weight);
  c.s.end_apart_m = root.positive("end_apart_m", c.s.end_apart_m);
  c.s.end_tilt_deg = root.positive("end_tilt_deg", c.s.end_tilt_deg);
  c.s.swing_weight = root.number("swing_weight", 0.0, 0.89, c.s.swing_weight);
  if (c.s.end_weight + c.s.swing_weight > 0.89)
    root.fail("swing_weight", "end_weight + swing_weight must stay below 0.9: a stand scores below any fall");
  c.s.swing_fraction = root.number("swing_fraction", 0.0, 1.0, c.s.swing_fraction);
  c.s.swing_min_deg = root.positive("swing_min_deg", c.s.swing_min_deg);
  const yaml::Fields s = root.at("score");
  s.known({"window_s", "gyro_limit_radps", "current_ref_A", "current_weight"});
  c.s.score.window_s = s.positive("window_s", c.s.score.window_s);
  c.s.score.gyro_limit_radps = s.positive("gyro_limit_radps", c.s.score.gyro_limit_radps);
  c.s.score.current_ref_A = s.positive("current_ref_A", c.s.score.current_ref_A);
  c.s.score.current_weight = s.number("current_weight", 0.0, 0.1, c.s.score.current_weight);
  if (!(c.s.after_s > c.s.score.window_s)) root.fail("after_s", "must exceed score.window_s");
  const yaml::Fields t = root.at("timing");
  const char* tk[4] = {"lunge_s", "hold_s", "recover_s", "stand_s"};
  t.known({tk[0], tk[1], tk[2], tk[3]});
  for (int k = 0; k < 4; ++k) {
    if (!t.has(tk[k])) continue;
    const std::vector<double> v = t.numbers(tk[k], 2, 1e-3, 10.0);
    if (!(v[0] < v[1])) t.fail(tk[k], "must be [lower, upper] with lower < upper");
    c.s.timing.lo_s[k] = v[0], c.s.timing.hi_s[k] = v[1];
  }
  const yaml::Fields joints = root.map("joints");
  joints.each([&](const std::string& name, const yaml::Fields& j) {
    const auto b = j.value<std::vector<double>>();
    if (b.size() != 2 || !(b[0] < b[1])) j.fail("", "must be [lower, upper] with lower < upper");
    const int index = c.sim.robot.joint_index(name);
    if (index < 0) j.fail("", "is not a joint of " + c.sim.robot.file);
    const int pi = c.pj.index(name);
    if (pi != index) j.fail("", "the policy's and the sim's joint orders differ");
    const double q0 = c.sim.robot.standing_q_rad[static_cast<std::size_t>(index)];
    if (q0 < b[0] || q0 > b[1]) j.fail("", "must contain the standing angle " + yaml::fmt(q0));
    if (b[0] < c.pj.lower_rad[pi] || b[1] > c.pj.upper_rad[pi])
      j.fail("", "must lie inside the joint limits");
    c.joints.push_back({name, index, b[0], b[1]});
  });
  const yaml::Fields answers = root.list("answers", 1);
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const yaml::Fields f = answers[i];
    f.known({"group", "direction", "rise_s", "table_rise_s", "pushes", "start"});
    const std::vector<double> band = f.numbers("rise_s", 2, 0.0, 10.0);
    if (!(band[0] < band[1])) f.fail("rise_s", "must be [min, max) with min < max");
    StepCell cell;
    cell.rise_min_s = band[0], cell.rise_max_s = band[1];
    cell.table_rise_min_s = band[0], cell.table_rise_max_s = band[1];
    if (f.has("table_rise_s")) {
      const std::vector<double> tb = f.numbers("table_rise_s", 2, 0.0, 10.0);
      if (!(tb[0] < tb[1])) f.fail("table_rise_s", "must be [min, max) with min < max");
      cell.table_rise_min_s = tb[0], cell.table_rise_max_s = tb[1];
    }
    // The group's region: the pushes must be of it.
    const std::string group =
        f.has("group") ? f.choice("group", {"chest", "side_shoulder", "side_knee"}) : "chest";
    cell.slot.side = group != "chest";
    const int region = group == "chest" ? 1 : group == "side_shoulder" ? 9 : 10;
    if (cell.slot.side) {
      cell.slot.group =
          group == "side_shoulder" ? policy::CoronalGroup::kShoulder : policy::CoronalGroup::kKnee;
      cell.slot.from = f.choice("direction", {"from_left", "from_right"}) == "from_left"
                           ? policy::CoronalSide::kFromLeft
                           : policy::CoronalSide::kFromRight;
    } else {
      cell.slot.dir = f.choice("direction", {"front", "behind"}) == "front"
                          ? policy::StepDir::kFront
                          : policy::StepDir::kBehind;
    }
    int same = 0;
    for (const StepCell& o : c.cells) {
      if (o.slot.name() != cell.slot.name()) continue;
      ++same;
      if (cell.table_rise_min_s < o.table_rise_max_s && o.table_rise_min_s < cell.table_rise_max_s)
        f.fail(f.has("table_rise_s") ? "table_rise_s" : "rise_s",
               "overlaps another answer's band for the same direction");
    }
    if (same >= policy::kMaxAnswers) f.fail("direction", "too many answers for one direction");
    if (f.has("start")) {
      const yaml::Fields st = f.map("start");
      for (const PoseJoint& j : c.joints) {
        if (!st.has(j.name)) st.fail(j.name, "missing: start lists every optimised joint");
        cell.lunge_start.push_back(st.number(j.name, j.lower_rad, j.upper_rad));
      }
      st.each([&](const std::string& name, const yaml::Fields& v) {
        bool known = false;
        for (const PoseJoint& j : c.joints) known = known || j.name == name;
        if (!known) v.fail("", "is not an optimised joint");
      });
    }
    const yaml::Fields pushes = f.list("pushes", 1);
    for (std::size_t k = 0; k < pushes.size(); ++k) {
      const std::string text = pushes[k].value<std::string>();
      try {
        sim::PushSpec p = sim::parse_push_spec(text);
        if (p.region != region)
          pushes[k].fail("", "a " + group + " answer is for R" + std::to_string(region) +
                                 " pushes");
        if (cell.slot.side) {
          // From the left: 90 degrees (0 front, 90 left, seen from above). In the closed loop a
          // push from the other side meets the answer's mirror, as in the policy (the robot need
          // not be the mirror of itself: docs/policy.md, "The sway preload"); open loop the
          // problem plays the answer as written, so its pushes come from the answer's side.
          const double s_left = std::sin(p.from_deg * 3.14159265358979323846 / 180.0);
          const bool left = cell.slot.from == policy::CoronalSide::kFromLeft;
          const bool sideways = s_left > 0.5 || s_left < -0.5;
          if (c.s.closed_loop ? !sideways : !(left ? s_left > 0.5 : s_left < -0.5))
            pushes[k].fail("", c.s.closed_loop
                                   ? std::string("must come from the left or the right")
                                   : std::string("must come from the ") +
                                         (left ? "left" : "right") + " (from=" +
                                         (left ? "left" : "right") +
                                         "; either side only with closed_loop)");
        }
        sim::check_push_in_run(p, p.t_s + c.s.after_s);
        cell.pushes.push_back(p);
      } catch (const ConfigError& e) {
        pushes[k].fail("", e.reason());
      }
      cell.push_text.push_back(text);
    }
    c.cells.push_back(std::move(cell));
  }
  return c;
}

}  // namespace poise::ga
