// poise-own-motion: how well the estimator's own-motion prediction (docs/estimation.md, "Own
// motion") explains what the servos draw while a controller answers a push. A controller meets
// one push; its command sequence is then replayed on a fresh simulated robot with no push, so
// whatever the servos draw there is the robot's own motion. Per current channel, over the window
// after the push's start, the RMS of the sim's true servo effort K·(I − I_idle) less each of
//   gravity    — the model's gravity torque on the measured pose (own_motion off),
//   command    — the own-motion prediction from the command (own_motion on, the YAML's settings),
//   true angles — the same inertial model on the simulator's true joint angles (no tracking lag),
// each low-passed as the lag-undone current is (lag_smoothing_s) and its standing offset removed.
// Exit 0 ok, 1 runtime failure, 2 bad command line or config.
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_config.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "estimators/push/push_estimator.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/campaign/campaign_config.hpp"
#include "tools/campaign/controllers.hpp"

namespace {

using namespace poise;

constexpr const char* kUsage =
    "usage: poise-own-motion --config CAMPAIGN.yaml --push SPEC [--controller NAME]\n"
    "                        [--policy FILE] [--seed N] [--window-s S] [--json OUT]\n"
    "  The controller (default poise) answers the push (the sim's REGION:MAGNITUDE@TIME[,...]);\n"
    "  its commands are replayed on a fresh robot with no push. Per current channel, the RMS over\n"
    "  --window-s (default 1) from the push's start of the sim's true servo effort less: the\n"
    "  gravity torque alone, the own-motion prediction from the command, and the same model on\n"
    "  the sim's true joint angles (docs/estimation.md, \"Own motion\").\n";

struct Stat {  // running RMS of one residual, its standing offset removed
  double lp = 0, pre_sum = 0, win_sq = 0;
  int pre_n = 0, win_n = 0;
  bool primed = false;
};

int run(int argc, char** argv) {
  const CliArgs args(argc, argv,
                     {.valued = {"--config", "--push", "--controller", "--policy", "--seed",
                                 "--window-s", "--json"},
                      .switches = {}});
  if (args.help()) {
    std::cout << kUsage;
    return kExitOk;
  }
  const std::string camp = args.required("--config");
  const std::string push_text = args.required("--push");
  const sim::PushSpec push = sim::parse_push_spec(push_text);
  const std::string controller = args.str("--controller", "poise");
  const auto seed = static_cast<uint64_t>(args.integer("--seed", 1, 0, 1'000'000'000));
  const double window_s = args.real("--window-s", 1.0, 0.01, 10.0);
  std::string a0 = "poise-own-motion", a1 = "--config", a3 = "--json", a4 = "/dev/null";
  char* cargv[] = {a0.data(), a1.data(), const_cast<char*>(camp.c_str()), a3.data(), a4.data()};
  const campaign::CampaignConfig cfg = campaign::load_campaign_config(5, cargv);
  const std::string policy = args.str("--policy", cfg.policy_yaml);
  const sim::SimConfig sc = sim::load_sim_config(cfg.sim_yaml);
  est::EstimatorConfig off = est::load_estimator_config(cfg.estimator_yaml, true, "");
  off.own_motion.enabled = false;
  est::EstimatorConfig on = off;
  on.own_motion.enabled = true;
  est::EstimatorConfig on_true = on;  // fed the true angles as its "command": no tracking lag
  on_true.own_motion.tracking_lag_s = 0;
  on_true.own_motion.mechanical_lag_s = 0;
  auto model = std::make_shared<const model::RobotModel>(model::load_robot_model(off.robot_yaml));
  const int nq = model->nq(), nch = off.current.n_channels;
  const auto period_ns = static_cast<int64_t>(std::llround(1e9 / cfg.rate_hz));
  const double t_push_s = push.t_s;
  const auto n_cycles =
      static_cast<int64_t>(std::llround((t_push_s + window_s + 0.1) * cfg.rate_hz));
  const double smooth_s = off.current.undo_filter_lag ? off.current.lag_smoothing_s
                                                      : off.current.cal[0].filter_tau_s;
  const double a = 1.0 - std::exp(-1.0 / (cfg.rate_hz * smooth_s));
  const double learn_s = off.baseline.learn_s;

  std::vector<std::array<double, kMaxJoints>> cmds;
  nlohmann::json out;
  out["push"] = push_text;
  out["controller"] = controller;
  out["seed"] = seed;
  out["window_s"] = window_s;
  for (int pass = 0; pass < 2; ++pass) {  // 0: the push answered; 1: its commands, no push
    sim::SimConfig s = sc;
    s.seed = seed;
    s.mode = sim::SimMode::kLockstep;
    sim::SimRobot robot(s);
    if (pass == 0) robot.schedule_push(push);
    est::PushEstimator e_off, e_on, e_true;
    e_off.init(off, model);
    e_on.init(on, model);
    e_true.init(on_true, model);
    const std::unique_ptr<PolicyStage> ctrl =
        campaign::make_controller(controller, {off.robot_yaml, model->standing(), policy});
    SensorFrame frame;
    JointCommand cmd, qcmd;
    cmd.n_joints = qcmd.n_joints = static_cast<uint16_t>(nq);
    for (int j = 0; j < nq; ++j) cmd.q_rad[j] = model->standing()[j];
    Estimate est, est_on, est_true;
    PolicyOutput po;
    std::vector<std::array<Stat, 3>> st(static_cast<std::size_t>(nch));
    std::vector<double> true_lp(static_cast<std::size_t>(nch), 0.0),
        true_pre(static_cast<std::size_t>(nch), 0.0), true_dev(static_cast<std::size_t>(nch), 0.0);
    for (int64_t k = 0; k < n_cycles; ++k) {
      const int64_t t = k * period_ns;
      const double t_s = static_cast<double>(t) * 1e-9;
      robot.read(t, frame);
      if (robot.fault().active) throw std::runtime_error("simulator fault");
      e_off.step(frame, cmd, t, est);
      e_on.step(frame, cmd, t, est_on);
      for (int j = 0; j < nq; ++j) qcmd.q_rad[j] = frame.joints.q_rad[j];
      e_true.step(frame, qcmd, t, est_true);
      if (pass == 0) {
        ctrl->step(est, frame, t, po);
        for (int j = 0; j < nq; ++j) cmd.q_rad[j] = po.q_target_rad[j];
        cmds.push_back(cmd.q_rad);
      } else {
        cmd.q_rad = cmds[static_cast<std::size_t>(k)];
      }
      cmd.t_ns = t;
      robot.write(t, cmd);
      const bool pre = t_s >= learn_s && t_s < t_push_s, win = t_s >= t_push_s;
      for (int c = 0; c < nch; ++c) {
        const int j = off.channel_joint[c];
        const double effort = off.current.cal[c].torque_Nm(robot.joint_supply_A(j));
        const double pred[3] = {std::abs(est.tau_gravity_Nm[j]), e_on.own_motion_effort_Nm(c),
                                e_true.own_motion_effort_Nm(c)};
        true_lp[c] += (k == 0 ? 1.0 : a) * (effort - true_lp[c]);
        for (int m = 0; m < 3; ++m) {
          Stat& x = st[c][m];
          x.lp += (x.primed ? a : 1.0) * (effort - pred[m] - x.lp);
          x.primed = true;
          if (pre) {
            x.pre_sum += x.lp;
            ++x.pre_n;
          } else if (win) {
            const double d = x.lp - x.pre_sum / std::max(1, x.pre_n);
            x.win_sq += d * d;
            ++x.win_n;
          }
        }
        if (pre) true_pre[c] = true_lp[c];
        if (win) true_dev[c] = std::max(true_dev[c], std::abs(true_lp[c] - true_pre[c]));
      }
    }
    nlohmann::json rows = nlohmann::json::array();
    for (int c = 0; c < nch; ++c) {
      auto rms = [&](int m) {
        const Stat& x = st[c][m];
        return std::sqrt(x.win_sq / std::max(1, x.win_n));
      };
      rows.push_back({{"channel", off.channel_short[c]},
                      {"gravity_Nm", rms(0)},
                      {"command_Nm", rms(1)},
                      {"true_angles_Nm", rms(2)},
                      {"effort_change_max_Nm", true_dev[c]}});
    }
    out[pass == 0 ? "pushed" : "replayed"] = rows;
  }
  std::printf("%s under %s, seed %llu: RMS of true servo effort less each prediction over %.2f s "
              "(N·m)\n",
              push_text.c_str(), controller.c_str(), static_cast<unsigned long long>(seed),
              window_s);
  for (const char* pass : {"pushed", "replayed"}) {
    std::printf("%s\n  %-4s %9s %9s %12s %11s\n", pass, "ch", "gravity", "command", "true angles",
                "max change");
    for (const auto& r : out[pass])
      std::printf("  %-4s %9.3f %9.3f %12.3f %11.3f\n", r["channel"].get<std::string>().c_str(),
                  r["gravity_Nm"].get<double>(), r["command_Nm"].get<double>(),
                  r["true_angles_Nm"].get<double>(), r["effort_change_max_Nm"].get<double>());
  }
  const std::string json_out = args.str("--json", "");
  if (!json_out.empty()) {
    std::ofstream f(json_out);
    if (!f) throw ConfigError(json_out, "--json", "cannot write");
    f << out.dump(1) << "\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return poise::run_program("poise-own-motion", run, argc, argv); }
