#include "tools/stance/stance_search.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "estimators/current/channel_calibration.hpp"
#include "policy/balance/policy_joints.hpp"
#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::stance {

namespace {

constexpr const char* kNames[kParams] = {"knee_rad", "ankle_rad", "hip_rad", "width_rad"};
constexpr int64_t kCycle_ns = 5'000'000;  // the controller's 200 Hz

}  // namespace

const char* param_name(int k) { return kNames[k]; }

StanceSearchConfig load_stance_search_config(const std::string& path) {
  const yaml::Fields root = yaml::Fields::load(path);
  StanceSearchConfig c;
  c.file = path;
  c.sim_yaml = root.file_path("sim");
  root.known({"sim", "settle_s", "wait_s", "measure_s", "max_tilt_deg", "max_rate_radps",
              "check_pushes", "check_s", "finalists", "refine_rounds", "params"});
  c.settle_s = root.number("settle_s", 0.1, 30, c.settle_s);
  c.wait_s = root.number("wait_s", 0, 30, c.wait_s);
  c.measure_s = root.number("measure_s", 0.05, 30, c.measure_s);
  c.max_tilt_deg = root.number("max_tilt_deg", 0.1, 45, c.max_tilt_deg);
  c.max_rate_radps = root.number("max_rate_radps", 0.001, 10, c.max_rate_radps);
  c.check_s = root.number("check_s", 0.1, 30, c.check_s);
  c.finalists = root.integer("finalists", 1, 100, c.finalists);
  c.refine_rounds = root.integer("refine_rounds", 0, 20, c.refine_rounds);
  if (root.has("check_pushes")) {
    const yaml::Fields pushes = root.list("check_pushes");
    c.check_pushes.clear();
    for (std::size_t i = 0; i < pushes.size(); ++i) {
      const auto s = pushes[i].value<std::string>();
      try {
        sim::parse_push_spec(s);
      } catch (const ConfigError& e) {
        root.fail("check_pushes", e.reason());
      }
      c.check_pushes.push_back(s);
    }
  }
  const yaml::Fields ps = root.at("params");
  for (int k = 0; k < kParams; ++k) {
    if (!ps.has(kNames[k])) continue;
    const yaml::Fields n = ps.at(kNames[k]);
    if (!n.node().IsMap() || !n.has("range") || n.at("range").size() != 2)
      n.fail("", "needs range: [lo, hi] and grid: N");
    const std::vector<double> r = n.numbers("range", 2, -1.5, 1.5);
    c.lo[k] = r[0];
    c.hi[k] = r[1];
    if (c.lo[k] > c.hi[k]) n.fail("range", "lo above hi");
    c.grid[k] = n.integer("grid", 1, 50, c.grid[k]);
  }
  return c;
}

StanceSearch::StanceSearch(const StanceSearchConfig& cfg)
    : cfg_(cfg), sim_(sim::load_sim_config(cfg.sim_yaml)) {}

std::vector<double> StanceSearch::stance_q(const StanceParams& p) const {
  std::vector<double> q = sim_.robot.standing_q_rad;
  const auto set = [&](const char* name, double v) {
    const int i = sim_.robot.joint_index(name);
    if (i >= 0) q[i] = v;
  };
  for (const char* side : {"l_", "r_"}) {
    const std::string s = side;
    const double out = s == "l_" ? 1.0 : -1.0;  // hip roll outwards: left +, right -
    set((s + "knee").c_str(), p[0]);
    set((s + "ankle_pitch").c_str(), -0.5 * p[0] + p[1]);
    set((s + "hip_pitch").c_str(), -0.5 * p[0] + p[2]);
    set((s + "hip_roll").c_str(), out * p[3]);
    set((s + "ankle_roll").c_str(), -out * p[3]);
  }
  return q;
}

StanceParams StanceSearch::default_params() const {
  const auto& q = sim_.robot.standing_q_rad;
  const double knee = q[sim_.robot.joint_index("l_knee")];
  return {knee, q[sim_.robot.joint_index("l_ankle_pitch")] + 0.5 * knee,
          q[sim_.robot.joint_index("l_hip_pitch")] + 0.5 * knee,
          q[sim_.robot.joint_index("l_hip_roll")]};
}

namespace {

// One run of the robot standing in q (optionally pushed), passively holding q.
struct RunStats {
  bool fallen = false;
  double sensed_A = 0, total_A = 0, max_tilt_deg = 0, max_rate_radps = 0;
};

RunStats run_stance(const sim::SimConfig& base, const std::vector<double>& q, double settle_s,
                    double wait_s, double measure_s, const std::string* push) {
  sim::SimConfig cfg = base;
  cfg.robot.standing_q_rad = q;
  cfg.settle_s = settle_s;
  sim::SimRobot robot(cfg);
  if (push) robot.schedule_push(sim::parse_push_spec(*push));
  est::ChannelCalibration chain;  // the robot's nominal chain, for its amps per count
  chain.adc_bits = cfg.robot.adc_bits;
  chain.vref_V = cfg.robot.vref_V;
  chain.gain_V_per_V = cfg.robot.gain_V_per_V;
  chain.shunt_ohm = cfg.robot.shunt_ohm;
  const double a_per_count = chain.amps_per_count();
  JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(q.size());
  for (size_t i = 0; i < q.size(); ++i) cmd.q_rad[i] = q[i];
  SensorFrame f{};
  RunStats st;
  const int64_t end_ns = static_cast<int64_t>((wait_s + measure_s) * 1e9);
  const int64_t measure_from_ns = static_cast<int64_t>(wait_s * 1e9);
  int n = 0;
  double tilt0 = -1;
  for (int64_t t = 0; t <= end_ns; t += kCycle_ns) {
    robot.read(t, f);
    cmd.t_ns = t;
    robot.write(t, cmd);
    if (robot.fault().active || robot.ground_truth().fallen) {
      st.fallen = true;
      break;
    }
    if (t < measure_from_ns) continue;
    // Stillness: the tilt may be anything the stance leans by, but must not drift.
    const double tilt = robot.ground_truth().tilt_deg;
    if (tilt0 < 0) tilt0 = tilt;
    st.max_tilt_deg = std::max(st.max_tilt_deg, std::abs(tilt - tilt0));
    const auto& g = f.imu.gyro_radps;
    st.max_rate_radps =
        std::max(st.max_rate_radps, std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
    double s = 0;
    for (int c = 0; c < f.current.n_channels; ++c) s += f.current.counts[c] * a_per_count;
    st.sensed_A += s;
    double tot = 0;
    for (int j = 0; j < robot.n_joints(); ++j) tot += robot.joint_supply_A(j);
    st.total_A += tot;
    ++n;
  }
  if (n > 0) st.sensed_A /= n, st.total_A /= n;
  return st;
}

}  // namespace

StanceEval StanceSearch::evaluate(const StanceParams& p) {
  if (const auto it = cache_.find(p); it != cache_.end()) return it->second;
  StanceEval e;
  e.p = p;
  e.q_rad = stance_q(p);
  // Limits from the URDF, through the policy's joint table (the same limits the policy obeys).
  static thread_local std::string limits_for;
  static thread_local policy::PolicyJoints pj;
  if (limits_for != sim_.robot.file)
    pj = policy::load_policy_joints(sim_.robot.file), limits_for = sim_.robot.file;
  e.within_limits = true;
  for (int i = 0; i < pj.nq; ++i)
    e.within_limits =
        e.within_limits && e.q_rad[i] >= pj.lower_rad[i] && e.q_rad[i] <= pj.upper_rad[i];
  if (!e.within_limits) return e;
  ++evaluations_;
  const RunStats st =
      run_stance(sim_, e.q_rad, cfg_.settle_s, cfg_.wait_s, cfg_.measure_s, nullptr);
  e.sensed_A = st.sensed_A;
  e.total_A = st.total_A;
  e.max_tilt_deg = st.max_tilt_deg;
  e.max_rate_radps = st.max_rate_radps;
  e.stable =
      !st.fallen && st.max_tilt_deg < cfg_.max_tilt_deg && st.max_rate_radps < cfg_.max_rate_radps;
  cache_[p] = e;
  return e;
}

void StanceSearch::check_pushes(StanceEval& e) {
  e.pushes_checked = true;
  e.pushes_ok = e.stable;
  for (const std::string& push : cfg_.check_pushes) {
    if (!e.pushes_ok) break;
    const RunStats st = run_stance(sim_, e.q_rad, cfg_.settle_s, cfg_.check_s, 0.0, &push);
    e.pushes_ok = !st.fallen;
  }
}

std::vector<StanceEval> StanceSearch::run(StanceEval& best, StanceEval& standard) {
  std::vector<StanceEval> all;
  standard = evaluate(default_params());
  check_pushes(standard);
  all.push_back(standard);
  // Grid.
  std::array<int, kParams> idx{};
  while (true) {
    StanceParams p{};
    for (int k = 0; k < kParams; ++k)
      p[k] = cfg_.grid[k] == 1
                 ? 0.5 * (cfg_.lo[k] + cfg_.hi[k])
                 : cfg_.lo[k] + (cfg_.hi[k] - cfg_.lo[k]) * idx[k] / (cfg_.grid[k] - 1);
    all.push_back(evaluate(p));
    int k = 0;
    while (k < kParams && ++idx[k] == cfg_.grid[k]) idx[k++] = 0;
    if (k == kParams) break;
  }
  const auto better = [](const StanceEval& a, const StanceEval& b) {
    if (a.stable != b.stable) return a.stable;
    return a.sensed_A < b.sensed_A;
  };
  // Coordinate descent around the best stable grid point, halving the steps each round.
  StanceEval cur = *std::min_element(all.begin(), all.end(), better);
  StanceParams step{};
  for (int k = 0; k < kParams; ++k)
    step[k] = cfg_.grid[k] > 1 ? (cfg_.hi[k] - cfg_.lo[k]) / (cfg_.grid[k] - 1) / 2 : 0;
  for (int r = 0; r < cfg_.refine_rounds && cur.stable; ++r) {
    for (int k = 0; k < kParams; ++k) {
      for (double sgn : {-1.0, 1.0}) {
        if (step[k] == 0) continue;
        StanceParams p = cur.p;
        p[k] = std::clamp(p[k] + sgn * step[k], cfg_.lo[k], cfg_.hi[k]);
        all.push_back(evaluate(p));
        if (better(all.back(), cur)) cur = all.back();
      }
    }
    for (double& s : step) s *= 0.5;
  }
  // Finalists: the cheapest stable ones, checked against the pushes; the cheapest that passes.
  std::vector<StanceEval*> stable;
  for (auto& e : all)
    if (e.stable && e.within_limits) stable.push_back(&e);
  std::sort(stable.begin(), stable.end(),
            [](const StanceEval* a, const StanceEval* b) { return a->sensed_A < b->sensed_A; });
  best = standard;
  bool found = false;
  for (int i = 0; i < static_cast<int>(stable.size()) && i < cfg_.finalists; ++i) {
    check_pushes(*stable[i]);
    if (stable[i]->pushes_ok) {
      best = *stable[i];
      found = true;
      break;
    }
  }
  if (!found && !stable.empty()) best = *stable.front();
  return all;
}

}  // namespace poise::stance
