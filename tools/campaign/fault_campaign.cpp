#include "tools/campaign/fault_campaign.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_config.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "estimators/push/push_estimator.hpp"
#include "policy/balance/make_controller.hpp"
#include "rt/config_error.hpp"
#include "rt/fixed_rate_loop.hpp"
#include "rt/loop_clock.hpp"
#include "rt/pipeline/pipeline.hpp"
#include "rt/poised/pipeline_setup.hpp"
#include "rt/poised/poised_config.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::campaign {
namespace {

struct Setup {
  PoisedConfig poised;
  sim::SimConfig sim;
  est::EstimatorConfig est;
  std::shared_ptr<const model::RobotModel> model;
  policy::PolicySetup policy;
  rt::PipelineConfig pipeline;
  faults::FaultTiming timing;
  std::string controller;
  std::vector<std::string> joint_names;
};

FaultTrial run_one(const Setup& s, const FaultCampaignConfig& cfg, const std::string& fault,
                   const std::string& scenario, uint64_t seed) {
  FaultTrial out;
  out.fault = fault;
  out.scenario = scenario;
  out.seed = seed;
  sim::SimConfig sc = s.sim;
  sc.seed = seed;
  sc.mode = sim::SimMode::kLockstep;
  sim::SimRobot robot(sc);
  const bool pushed = scenario == "pushed";
  if (pushed) {
    char text[64];
    std::snprintf(text, sizeof text, "%s@%.4f", cfg.push.c_str(), cfg.t_ref_s);
    robot.schedule_push(sim::parse_push_spec(text));
  }
  rt::VirtualClock clock(0);
  std::unique_ptr<faults::FaultyRobot> faulty;
  RobotIo* io = &robot;
  if (!fault.empty()) {
    out.spec = faults::parse_fault_spec(fault, s.joint_names, "--faults");
    out.spec.t_s += cfg.t_ref_s + (pushed ? cfg.push_lead_s : 0.0);
    faulty = std::make_unique<faults::FaultyRobot>(robot, std::vector<faults::FaultSpec>{out.spec},
                                                   s.timing, seed, &robot, &clock);
    io = faulty.get();
  }
  est::PushEstimator estimator;
  estimator.init(s.est, s.model);
  std::unique_ptr<PolicyStage> controller =
      policy::make_controller(s.controller, s.policy.joints, s.policy.table, s.policy.cfg);
  rt::Pipeline pipeline;
  pipeline.init(s.pipeline, *io, estimator, *controller, s.poised.file);

  const auto period_ns = static_cast<int64_t>(std::llround(1e9 / s.poised.rate_hz));
  const double dt_s = 1.0 / s.poised.rate_hz;
  const auto cycles = static_cast<uint64_t>(std::llround((cfg.t_ref_s + cfg.after_s) * s.poised.rate_hz));
  rt::FixedRateLoop loop(clock, period_ns);
  const rt::JointLimits& lim = s.pipeline.limits;
  JointCommand prev;
  prev.q_rad = s.pipeline.safe_stance_rad;
  rt::CycleRecord rec;
  uint64_t overruns_seen = 0;
  int64_t t0 = -1;
  loop.run(cycles, [&](const rt::CycleInfo& c) {
    std::memset(static_cast<void*>(&rec), 0, sizeof rec);
    const bool overran = loop.stats().overruns != overruns_seen;
    overruns_seen = loop.stats().overruns;
    pipeline.step(c, overran, rec);
    if (t0 < 0) t0 = c.deadline_ns;
    if (faulty) faulty->observe(rec.t_ns, rec.safe_reasons, rec.health, overran);
    // The limits, checked here on their own: what reached the servos.
    const double skipped = 1.0 + static_cast<double>(c.deadline_ns - prev.t_ns - period_ns) /
                                     static_cast<double>(period_ns);
    for (int j = 0; j < lim.n_joints; ++j) {
      const double q = rec.cmd.q_rad[j];
      const bool rate_ok = prev.t_ns == 0 || std::abs(q - prev.q_rad[j]) <=
                                                 lim.v_max_radps[j] * dt_s * std::max(1.0, skipped) + 1e-9;
      if (!std::isfinite(q) || q < lim.q_min_rad[j] - 1e-12 || q > lim.q_max_rad[j] + 1e-12 ||
          !rate_ok) {
        ++out.commands_outside_limits;
        break;
      }
    }
    prev = rec.cmd;
    prev.t_ns = c.deadline_ns;
    out.ended_s = static_cast<double>(c.deadline_ns - t0) * 1e-9;
    if (rec.in.fault & kDriverFaultSimUnstable) {
      out.sim_unstable = true;
      return false;
    }
    if (rec.in.fault & kDriverFaultDeviceLost) {  // as poised: a lost device ends the run
      out.device_lost_ended_run = true;
      return false;
    }
    return true;
  });
  if (faulty) out.outcome = faulty->outcome(0);
  out.fell = robot.ground_truth().fallen;
  out.max_tilt_deg = robot.ground_truth().max_tilt_deg;
  out.safe_mode_entries = pipeline.safety().entries();
  out.overruns = loop.stats().overruns;
  // Outcome times relative to the run's start, as the report gives them.
  if (faulty) {
    const int64_t f0 = faulty->t0_ns();
    auto rel = [&](int64_t& ns) {
      if (ns >= 0) ns -= f0;
    };
    rel(out.outcome.start_ns);
    rel(out.outcome.end_ns);
    rel(out.outcome.detected_ns);
    rel(out.outcome.safe_mode_left_ns);
  }
  return out;
}

}  // namespace

std::vector<std::string> standard_faults() {
  return {"current_board:stale@0+0.3",  "current_board:nan@0+0.3",
          "current_board:stuck@0+0.3",  "current_board:noise@0+0.3,sigma_A=0.06",
          "current_board:dead@0+0.3",   "imu:stale@0+0.3",
          "imu:nan@0+0.3",              "imu:stuck@0+0.3",
          "imu:noise@0+0.3,sigma=0.5",  "imu:dead@0+0.3",
          "servos:stale@0+0.3",         "servos:nan@0+0.3",
          "servos:dead@0+0.3",          "servo:LH:limp@0+1.0",
          "servo:LK:limp@0+1.0",        "servo:LAL:limp@0+1.0",
          "loop:overrun@0+0.03",        "loop:overrun@0+0.2",
          "current_board:dead@0+1.5"};
}

std::vector<FaultTrial> run_fault_campaign(const FaultCampaignConfig& cfg) {
  Setup s;
  s.poised = load_poised_config(cfg.poised_yaml);
  if (s.poised.sim.empty()) throw ConfigError(s.poised.file, "sim", "is needed for --faults");
  s.sim = sim::load_sim_config(s.poised.sim);
  s.est = est::load_estimator_config(s.poised.estimator);
  s.model = std::make_shared<const model::RobotModel>(model::load_robot_model(s.poised.robot));
  s.policy = policy::load_policy_setup(s.poised.policy);
  const PoisedConfig& pc = s.poised;
  yaml::require_same_robot(pc.sim, "robot", s.sim.robot.file, pc.file, pc.robot);
  yaml::require_same_robot(pc.estimator, "robot", s.est.robot_yaml, pc.file, pc.robot);
  yaml::require_same_robot(pc.policy, "robot", s.policy.cfg.robot_yaml, pc.file, pc.robot);
  s.pipeline = make_pipeline_config(s.poised, *s.model, s.est, s.policy.joints);
  s.timing = fault_timing(s.poised, *s.model, s.pipeline.channels);
  s.controller = cfg.controller.empty() ? s.poised.controller : cfg.controller;
  s.est.controller = s.controller;  // its own magnitude regression, when trained for it
  for (const auto& j : s.model->joints) s.joint_names.push_back(j.short_name);
  policy::make_controller(s.controller, s.policy.joints, s.policy.table, s.policy.cfg);
  for (const std::string& f : cfg.faults) faults::parse_fault_spec(f, s.joint_names, "--faults");

  struct Job {
    std::string fault, scenario;
    uint64_t seed;
  };
  std::vector<Job> jobs;
  for (const char* scenario : {"standing", "pushed"})
    for (int k = 0; k < cfg.seeds; ++k) {
      const uint64_t seed = cfg.seed + static_cast<uint64_t>(k);
      jobs.push_back({"", scenario, seed});
      for (const std::string& f : cfg.faults) jobs.push_back({f, scenario, seed});
    }
  std::vector<FaultTrial> results(jobs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex err_mu;
  std::exception_ptr err;
  const int n_threads = std::max(
      1, cfg.threads > 0 ? cfg.threads : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < n_threads; ++t)
    pool.emplace_back([&] {
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= jobs.size()) return;
        try {
          results[i] = run_one(s, cfg, jobs[i].fault, jobs[i].scenario, jobs[i].seed);
        } catch (...) {
          std::lock_guard<std::mutex> lock(err_mu);
          if (!err) err = std::current_exception();
        }
        const std::size_t d = done.fetch_add(1) + 1;
        if (cfg.progress) std::fprintf(stderr, "\rfault trials %zu/%zu", d, jobs.size());
      }
    });
  for (std::thread& t : pool) t.join();
  if (cfg.progress) std::fprintf(stderr, "\n");
  if (err) std::rethrow_exception(err);
  return results;
}

nlohmann::json fault_trial_row(const FaultTrial& t) {
  const faults::FaultOutcome& o = t.outcome;
  auto ms = [](int64_t ns) -> nlohmann::json {
    return ns >= 0 ? nlohmann::json(static_cast<double>(ns) * 1e-6) : nlohmann::json(nullptr);
  };
  nlohmann::json j = {{"fault", t.fault},
                      {"scenario", t.scenario},
                      {"seed", t.seed},
                      {"fell", t.fell},
                      {"max_tilt_deg", t.max_tilt_deg},
                      {"commands_outside_limits", t.commands_outside_limits},
                      {"safe_mode_entries", t.safe_mode_entries},
                      {"overruns", t.overruns},
                      {"device_lost_ended_run", t.device_lost_ended_run},
                      {"sim_unstable", t.sim_unstable},
                      {"ended_s", t.ended_s}};
  if (!t.fault.empty()) {
    j["start_s"] = static_cast<double>(o.start_ns) * 1e-9;
    j["detected"] = o.detected_ns >= 0;
    j["detected_after_ms"] =
        o.detected_ns >= 0 ? ms(o.detected_ns - o.start_ns) : nlohmann::json(nullptr);
    j["safe_mode_reasons"] = rt::safe_reason_names(o.reasons_caused);
    j["health"] = rt::health_names(o.health_caused);
    j["safe_mode_left"] = o.ended && o.safe_mode_left;
    j["recovery_ms"] = o.safe_mode_left_ns >= 0 && o.end_ns >= 0
                           ? ms(o.safe_mode_left_ns - o.end_ns)
                           : nlohmann::json(nullptr);
    j["device_lost"] = o.device_lost;
  }
  return j;
}

nlohmann::json fault_summary(const FaultCampaignConfig& cfg, const std::vector<FaultTrial>& trials) {
  std::map<std::pair<std::string, uint64_t>, bool> base_fell;
  for (const FaultTrial& t : trials)
    if (t.fault.empty()) base_fell[{t.scenario, t.seed}] = t.fell;
  nlohmann::json rows = nlohmann::json::array();
  for (const char* scenario : {"standing", "pushed"}) {
    // The trials without a fault first: their falls and limits are the reference.
    std::vector<std::string> names{""};
    names.insert(names.end(), cfg.faults.begin(), cfg.faults.end());
    for (const std::string& f : names) {
      int n = 0, detected = 0, fell = 0, base = 0, left = 0, lost = 0;
      uint64_t outside = 0;
      double det_max = -1, rec_max = -1;
      for (const FaultTrial& t : trials) {
        if (t.fault != f || t.scenario != scenario) continue;
        ++n;
        fell += t.fell;
        base += base_fell[{t.scenario, t.seed}];
        outside += t.commands_outside_limits;
        lost += t.device_lost_ended_run;
        if (f.empty()) continue;
        const faults::FaultOutcome& o = t.outcome;
        if (o.detected_ns >= 0) {
          ++detected;
          det_max = std::max(det_max, static_cast<double>(o.detected_ns - o.start_ns) * 1e-6);
        }
        if (o.ended && o.safe_mode_left) ++left;
        if (o.safe_mode_left_ns >= 0 && o.end_ns >= 0)
          rec_max = std::max(rec_max, static_cast<double>(o.safe_mode_left_ns - o.end_ns) * 1e-6);
      }
      nlohmann::json r = {{"fault", f.empty() ? "(none)" : f}, {"scenario", scenario},
                          {"trials", n},        {"fell", fell},
                          {"fell_without_fault", base},
                          {"commands_outside_limits", outside},
                          {"device_lost_ended_run", lost}};
      if (!f.empty()) {
        r["detected"] = detected;
        r["detected_after_ms_max"] = det_max >= 0 ? nlohmann::json(det_max) : nlohmann::json(nullptr);
        r["safe_mode_left"] = left;
        r["recovery_ms_max"] = rec_max >= 0 ? nlohmann::json(rec_max) : nlohmann::json(nullptr);
      }
      rows.push_back(r);
    }
  }
  return rows;
}

std::string fault_summary_text(const nlohmann::json& summary) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-38s %-8s %6s %8s %9s %6s %6s %8s %7s %9s\n", "fault",
                "scenario", "trials", "detected", "det_ms_max", "fell", "base", "outside", "left",
                "recov_ms");
  o << line;
  for (const auto& r : summary) {
    auto num = [&](const char* k) {
      return r.contains(k) && !r[k].is_null() ? r[k].dump() : std::string("-");
    };
    std::snprintf(line, sizeof line, "%-38s %-8s %6s %8s %9s %6s %6s %8s %7s %9s\n",
                  r["fault"].get<std::string>().c_str(), r["scenario"].get<std::string>().c_str(),
                  num("trials").c_str(), num("detected").c_str(),
                  num("detected_after_ms_max").c_str(), num("fell").c_str(),
                  num("fell_without_fault").c_str(), num("commands_outside_limits").c_str(),
                  num("safe_mode_left").c_str(), num("recovery_ms_max").c_str());
    o << line;
  }
  return o.str();
}

}  // namespace poise::campaign
