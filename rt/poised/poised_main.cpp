// poised: the balance controller. One process: start-up (configuration, allocation, mlockall,
// pinning, SCHED_FIFO), then the fixed-rate pipeline on the RT thread, telemetry and recording
// on their own threads, a report at the end. See docs/architecture.md and `poised --help`.

#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "drivers/faults/faulty_robot.hpp"
#include "drivers/replay/replay_robot.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/push/imu_only_detector.hpp"
#include "estimators/push/push_estimator.hpp"
#include "ipc/telemetry/telemetry_config.hpp"
#include "ipc/telemetry/telemetry_publisher.hpp"
#include "policy/balance/make_controller.hpp"
#include "policy/balance/policy_names.hpp"
#include "policy/balance/transition_log.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/fixed_rate_loop.hpp"
#include "rt/pipeline/pipeline.hpp"
#include "rt/pipeline/recorder.hpp"
#include "rt/pipeline/safety_supervisor.hpp"
#include "rt/poised/link_report.hpp"
#include "rt/poised/pipeline_setup.hpp"
#include "rt/poised/poised_config.hpp"
#include "rt/poised/poised_report.hpp"
#include "rt/poised/push_event_log.hpp"
#include "rt/poised/telemetry_fill.hpp"
#include "rt/yaml_fields.hpp"
#include "rt/rt_setup.hpp"
#include "rt/timing_report.hpp"
#include "rt/watchdog.hpp"
#ifdef POISE_HAVE_SIM
#include "drivers/sim/sim_robot.hpp"
#endif
#ifdef POISE_HAVE_HW
#include "drivers/hw/hw_robot.hpp"
#include "drivers/hw/hw_robot_config.hpp"
#include "drivers/hw/link_health.hpp"
#endif

using namespace poise;

namespace {

constexpr const char* kHelp = R"(usage: poised --config FILE [options]

The poise balance controller: reads the leg servos' currents and the IMU, estimates pushes,
and moves the legs into balancing poses, at a fixed rate on a real-time thread.

  --config FILE        poised configuration (e.g. config/tigerbot.yaml)          (required)
  --driver D           sim (default) | hw | replay
  --rate HZ            loop rate, 50..2000 (default: the configuration's rate_hz)
  --duration S         run for S seconds of loop time
  --cycles N           run N cycles (default: until SIGINT/SIGTERM; replay: the recording)
  --deterministic      virtual clock, lockstep simulation: same inputs, same outputs
  --seed N             simulator noise seed (default: the sim configuration's)
  --push SPEC          simulated push REGION:MAGNITUDE@TIME, e.g. R1:medium@1.0, R9:2.5Nm@0.5
                       (repeatable; see docs/sim.md for from=, dur=, shape=)
  --controller NAME    poise | thesis | passive | ankle | hip | imu_step (default: the configuration's)
  --estimator KIND     current | imu (default: the configuration's)
  --report FILE.json   write the run's report here
  --record FILE        write every cycle's inputs and outputs here
  --input FILE         the recording to replay (with --driver replay)
  --no-telemetry       do not publish over DDS
  --fault SPEC         inject a fault in the simulator, WHAT:KIND@T[+DUR][,OPTION], e.g.
                       imu:nan@2+0.2, current_board:stuck@2+0.5, servo:r_knee:limp@2,
                       loop:overrun@2+0.03 (repeatable; see docs/faults.md); a noise burst's
                       sigma: current_board:noise@2+0.1,sigma_A=0.06 in amps (any board),
                       imu:noise@2+0.1,sigma=0.5 in rad/s and m/s^2

Without real-time privileges (CAP_SYS_NICE, CAP_IPC_LOCK) the loop runs on the normal
scheduler and says so once. Exit codes: 0 ok, 1 runtime failure (the simulation became unstable,
a device was lost for good, a replay did not reproduce its outputs, a write failed), 2 bad
command line or configuration.
)";

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true, std::memory_order_relaxed); }

// What the command line asks of this run, on top of the configuration file.
struct RunOptions {
  std::string driver = "sim";  // sim | hw | replay
  bool deterministic = false;
  uint64_t cycles = 0;  // 0: until SIGINT/SIGTERM
  std::vector<std::string> pushes;
  std::vector<std::string> faults;  // --fault specs, parsed once the joints are known
  bool telemetry = true;
  std::string record_path, report_path, input_path;  // "" when not given
};

// Step 1: the command line, checked, with what it overrides in the configuration.
RunOptions read_run_options(const CliArgs& args, PoisedConfig& cfg) {
  RunOptions o;
  o.driver = args.str("--driver", "sim");
  if (o.driver != "sim" && o.driver != "hw" && o.driver != "replay") {
    throw ConfigError("command line", "--driver", "'" + o.driver + "': use sim, hw or replay");
  }
  cfg.rate_hz = args.real("--rate", cfg.rate_hz, rt::kMinRateHz, rt::kMaxRateHz);
  cfg.controller = args.str("--controller", cfg.controller);
  cfg.estimator_kind = args.str("--estimator", cfg.estimator_kind);
  if (cfg.estimator_kind != "current" && cfg.estimator_kind != "imu") {
    throw ConfigError("command line", "--estimator", "'" + cfg.estimator_kind +
                                                         "': use current or imu");
  }
  o.deterministic = args.has("--deterministic");
  o.faults = args.all("--fault");
  if (!o.faults.empty() && o.driver != "sim") {
    throw ConfigError("command line", "--fault", "faults are injected in the simulator only");
  }
  if (args.has("--duration") && args.has("--cycles")) {
    throw ConfigError("command line", "--duration", "give --duration or --cycles, not both");
  }
  o.input_path = args.str("--input", "");
  if (o.driver == "replay") {
    o.input_path = args.required("--input");
    o.deterministic = true;  // a replay runs on the recorded clock
  } else if (args.has("--input")) {
    throw ConfigError("command line", "--input", "only with --driver replay");
  }
  if (args.has("--duration")) {
    const double d = args.real("--duration", 0, 1e-3, 1e7);
    o.cycles = static_cast<uint64_t>(d * cfg.rate_hz + 0.5);
  }
  o.cycles = static_cast<uint64_t>(
      args.integer("--cycles", static_cast<int64_t>(o.cycles), 1, INT64_MAX));
  o.pushes = args.all("--push");
  if (!o.pushes.empty() && o.driver != "sim") {
    throw ConfigError("command line", "--push", "pushes are injected in the simulator only");
  }
  o.telemetry = !args.has("--no-telemetry") && !cfg.telemetry.empty();
  o.record_path = args.str("--record", "");
  o.report_path = args.str("--report", "");
  return o;
}

// The robot this run drives: the simulator, the hardware or a recording.
struct Robot {
  std::unique_ptr<RobotIo> owner;
  std::unique_ptr<ReplayRobot> replay;
  std::unique_ptr<faults::FaultyRobot> faulty;  // between the robot and the pipeline, if asked
  RobotIo* io = nullptr;
#ifdef POISE_HAVE_SIM
  sim::SimRobot* sim = nullptr;
#endif
#ifdef POISE_HAVE_HW
  hw::HwRobot* hw = nullptr;
#endif
  uint64_t seed = 0;  // the simulator's noise seed (0 elsewhere)
};

// Step 2: open the robot the model describes. A replay sets the rate and the length of the run.
Robot open_robot(PoisedConfig& cfg, RunOptions& o, const CliArgs& args,
                 const model::RobotModel& model) {
  Robot r;
  if (o.driver == "replay") {
    r.replay = std::make_unique<ReplayRobot>(o.input_path);
    if (!r.replay->warning().empty()) {
      std::fprintf(stderr, "poised: %s\n", r.replay->warning().c_str());
    }
    cfg.rate_hz = r.replay->header().rate_hz;  // a replay runs at the recorded rate
    if (o.cycles == 0 || o.cycles > r.replay->cycles()) o.cycles = r.replay->cycles();
    r.io = r.replay.get();
  } else if (o.driver == "sim") {
#ifdef POISE_HAVE_SIM
    if (cfg.sim.empty()) throw ConfigError(cfg.file, "sim", "is needed for --driver sim");
    sim::SimConfig sc = sim::load_sim_config(cfg.sim);
    yaml::require_same_robot(cfg.sim, "robot", sc.robot.file, cfg.file, cfg.robot);
    sc.mode = o.deterministic ? sim::SimMode::kLockstep : sim::SimMode::kRealTime;
    sc.seed = static_cast<uint64_t>(
        args.integer("--seed", static_cast<int64_t>(sc.seed), 0, INT64_MAX));
    r.seed = sc.seed;
    auto s = std::make_unique<sim::SimRobot>(sc);
    const double duration_s = static_cast<double>(o.cycles) / cfg.rate_hz;
    for (const auto& text : o.pushes) {
      const sim::PushSpec p = sim::parse_push_spec(text);
      if (o.cycles > 0) sim::check_push_in_run(p, duration_s);
      s->schedule_push(p);
    }
    r.sim = s.get();
    r.owner = std::move(s);
#else
    (void)args;
    throw ConfigError("command line", "--driver", "sim: this build has no simulator "
                                                  "(configured with POISE_WITH_SIM=OFF)");
#endif
  } else {
#ifdef POISE_HAVE_HW
    if (cfg.hw.empty()) throw ConfigError(cfg.file, "hw", "is needed for --driver hw");
    auto h = std::make_unique<hw::HwRobot>(hw::load_hw_robot_config(cfg.hw, model));
    r.hw = h.get();
    r.owner = std::move(h);
#else
    throw ConfigError("command line", "--driver", "hw: this build has no hardware drivers");
#endif
  }
  if (r.io == nullptr) r.io = r.owner.get();
  return r;
}

// The estimator and the policy the pipeline runs, and the configurations they came from.
struct Stages {
  est::EstimatorConfig ecfg;
  policy::PolicySetup policy;
  std::unique_ptr<EstimatorStage> estimator;
  std::unique_ptr<PolicyStage> controller;
};

// Step 3: the estimator and the controller, each from its own configuration.
Stages make_stages(const PoisedConfig& cfg, const std::shared_ptr<const model::RobotModel>& model) {
  Stages st;
  if (cfg.estimator.empty()) throw ConfigError(cfg.file, "estimator", "is missing");
  st.ecfg = est::load_estimator_config(cfg.estimator);
  st.ecfg.controller = cfg.controller;  // its own magnitude regression, when trained for it
  yaml::require_same_robot(cfg.estimator, "robot", st.ecfg.robot_yaml, cfg.file, cfg.robot);
  if (cfg.estimator_kind == "current") {
    auto e = std::make_unique<est::PushEstimator>();
    e->init(st.ecfg, model);
    st.estimator = std::move(e);
  } else {
    auto e = std::make_unique<est::ImuOnlyDetector>();
    e->init(st.ecfg, est::imu_torque_model(*model));
    st.estimator = std::move(e);
  }
  if (cfg.policy.empty()) throw ConfigError(cfg.file, "policy", "is missing");
  st.policy = policy::load_policy_setup(cfg.policy);
  yaml::require_same_robot(cfg.policy, "robot", st.policy.cfg.robot_yaml, cfg.file, cfg.robot);
  const policy::PolicySetup& ps = st.policy;
  st.controller =
      policy::make_controller(cfg.controller, ps.joints, ps.table, ps.cfg, &*ps.robot,
                              ps.step_table());
  return st;
}

// Step 4: the simulated faults asked for (--fault), between the robot and the pipeline where a
// real board's would be, on the loop's clock.
void add_faults(const PoisedConfig& cfg, const RunOptions& o, const model::RobotModel& model,
                const rt::PipelineConfig& pc, rt::LoopClock& clock, Robot& robot) {
  if (o.faults.empty()) return;
  std::vector<std::string> joint_names;
  for (const auto& j : model.joints) joint_names.push_back(j.short_name);
  std::vector<faults::FaultSpec> specs;
  const double duration_s = static_cast<double>(o.cycles) / cfg.rate_hz;
  for (const auto& text : o.faults) {
    specs.push_back(faults::parse_fault_spec(text, joint_names));
    if (o.cycles > 0) faults::check_fault_in_run(specs.back(), duration_s);
  }
  const faults::FaultTiming ft = fault_timing(cfg, model, pc.channels);
  LimpServos* limp = nullptr;
#ifdef POISE_HAVE_SIM
  limp = robot.sim;
#endif
  robot.faulty =
      std::make_unique<faults::FaultyRobot>(*robot.io, specs, ft, robot.seed, limp, &clock);
  robot.io = robot.faulty.get();
}

// Where the RT thread's records go, each over a ring to its own thread.
struct Outputs {
  rt::SpscRing<TelemetryRecord> tel_records;
  rt::SpscRing<TelemetryEvent> tel_events{256};
  std::unique_ptr<TelemetryPublisher> publisher;
  std::unique_ptr<rt::Recorder> recorder;
  explicit Outputs(std::size_t telemetry_ring) : tel_records(telemetry_ring) {}
};

// Step 5: telemetry and the recorder, as asked.
std::unique_ptr<Outputs> open_outputs(const PoisedConfig& cfg, const RunOptions& o,
                                      const model::RobotModel& model, uint64_t seed) {
  auto out = std::make_unique<Outputs>(static_cast<std::size_t>(cfg.telemetry_ring));
  if (o.telemetry) {
    // The names label every sample from the first: the URDF's joint names (ROS 2 tools
    // match them against the URDF), the short labels for people, the channels'.
    TelemetryNames names;
    for (const auto& j : model.joints) {
      names.joint_names.push_back(j.name);
      names.joint_labels.push_back(j.short_name);
    }
    for (const auto& c : model.current_channels) {
      names.channel_names.push_back(model.joints[c.joint].short_name);
    }
    names.safe_reason_names = rt::safe_reason_bit_names();
    out->publisher = std::make_unique<TelemetryPublisher>(load_telemetry_config(cfg.telemetry),
                                                          names, out->tel_records,
                                                          out->tel_events);
  }
  if (!o.record_path.empty()) {
    rt::RecordingHeader h;
    h.rate_hz = cfg.rate_hz;
    h.seed = seed;
    h.n_joints = static_cast<uint32_t>(model.nq());
    h.n_channels = static_cast<uint32_t>(model.current_channels.size());
    std::snprintf(h.driver, sizeof h.driver, "%s", o.driver.c_str());
    std::snprintf(h.config, sizeof h.config, "%s", cfg.file.c_str());
    out->recorder = std::make_unique<rt::Recorder>(o.record_path, h,
                                                   static_cast<std::size_t>(cfg.record_ring),
                                                   std::chrono::milliseconds(cfg.record_flush_ms));
  }
  return out;
}

// What telemetry says once about the run: how the loop runs.
TelemetryStatus telemetry_status(const rt::RtStatus& status, double rate_hz) {
  TelemetryStatus ts;
  ts.realtime = status.policy == "SCHED_FIFO" && !status.degraded;
  ts.sched_policy = status.policy;
  ts.priority = status.priority;
  ts.cpu = status.cpu;
  ts.mlocked = status.mlocked;
  ts.rate_hz = rate_hz;
  ts.message = status.degraded ? status.message : "real-time privileges granted";
  return ts;
}

// A driver fault after which the run cannot go on: the loop ends on it.
constexpr uint32_t kRunEndingFaults =
    kDriverFaultSimUnstable | kDriverFaultDeviceLost | kDriverFaultEndOfInput;

// What the loop leaves for the report.
struct RunResult {
  rt::RtStatus status;
  uint64_t allocations = 0;
  uint64_t replay_mismatches = 0;
  int64_t first_mismatch = -1;
  uint64_t telemetry_dropped_events = 0;
  double wall_s = 0;
};

// Step 6: the fixed-rate loop on the RT thread until the run ends: the cycles asked for, a
// run-ending driver fault, or SIGINT/SIGTERM. Nothing in the loop allocates (counted).
RunResult run_loop(const PoisedConfig& cfg, const RunOptions& o, Robot& robot,
                   rt::Pipeline& pipeline, Outputs& out, PushEventLog& events,
                   policy::TransitionLog& transitions, rt::FixedRateLoop& loop,
                   rt::VirtualClock& virt, int64_t period_ns) {
  RunResult res;
  rt::Watchdog watchdog([&] { return loop.completed_cycles(); });
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // Telemetry first (and, if asked, its readers), then the robot.
  if (out.publisher) {
    // Above everything on the normal scheduler, below the loop (validated): a build or any
    // other load cannot keep the thread that drains the telemetry ring off the CPU.
    out.publisher->start(cfg.rt.telemetry_priority);
    const rt::RtStatus ts = out.publisher->thread_status();
    if (ts.degraded) std::fprintf(stderr, "poised: telemetry thread: %s\n", ts.message.c_str());
    const uint32_t wait_ms = out.publisher->config().wait_for_readers_ms;
    if (wait_ms > 0 && !out.publisher->wait_for_readers(std::chrono::milliseconds(wait_ms),
                                                        out.publisher->published_topics())) {
      std::fprintf(stderr, "poised: no reader on every telemetry topic after %u ms, running\n",
                   wait_ms);
    }
  }
  robot.io->activate();
  if (out.recorder) out.recorder->start();
  watchdog.start();

  std::atomic<bool> rt_started{false};  // res.status is set: tell the log and telemetry
  std::atomic<bool> rt_done{false};
  const auto wall_start = std::chrono::steady_clock::now();
  std::thread rt_thread([&] {
    res.status = rt::apply_rt_config(cfg.rt);
    rt_started.store(true, std::memory_order_release);
    rt::CycleRecord rec;
    TelemetryRecord tr;
    TelemetryFill fill;
    std::array<TelemetryEvent, TelemetryFill::kMaxEvents> tel_cycle_events{};
    uint64_t overruns_seen = 0;
    ReplayRobot* const replay = robot.replay.get();
    rt::AllocScope scope;  // after start-up, nothing may allocate
    loop.run(o.cycles, [&](const rt::CycleInfo& c) {
      // Padding too: recordings are compared byte for byte.
      std::memset(static_cast<void*>(&rec), 0, sizeof rec);
      const bool overran = loop.stats().overruns != overruns_seen;
      overruns_seen = loop.stats().overruns;
      pipeline.step(c, overran, rec);
      events.record(rec.est, rec.t_ns);
      transitions.record(rec.pol);
      if (robot.faulty) robot.faulty->observe(rec.t_ns, rec.safe_reasons, rec.health, overran);
      if (replay) {
        const rt::CycleRecord& want = replay->current();
        if (std::memcmp(reinterpret_cast<const char*>(&rec) + rt::kCycleRecordOutputOffset,
                        reinterpret_cast<const char*>(&want) + rt::kCycleRecordOutputOffset,
                        sizeof rec - rt::kCycleRecordOutputOffset) != 0) {
          if (res.first_mismatch < 0) res.first_mismatch = static_cast<int64_t>(c.index);
          ++res.replay_mismatches;
        }
        // The recorded run missed deadlines here (an overrun): take this cycle as long, so
        // that the loop skips the same deadlines and counts the same overrun.
        const int64_t next = replay->next_t_ns();
        if (next > c.deadline_ns + period_ns) virt.advance(next - period_ns + 1 - virt.now_ns());
      }
      if (out.recorder) {
        if (o.deterministic) {
          out.recorder->push_or_wait(rec);
        } else {
          (void)out.recorder->push(rec);  // a full ring is counted as dropped
        }
      }
      if (out.publisher) {
        fill.record(rec, c, loop.stats(), pipeline.safety().reasons(), tr);
        (void)out.tel_records.try_push(tr);  // the ring counts drops
        const int n = fill.events(rec, tel_cycle_events);
        for (int k = 0; k < n; ++k) {
          if (!out.tel_events.try_push(tel_cycle_events[static_cast<std::size_t>(k)])) {
            ++res.telemetry_dropped_events;
          }
        }
      }
      // The cycle that saw the fault has written the safe stance; the run ends on it.
      if (rec.in.fault & kRunEndingFaults) return false;
      return !g_stop.load(std::memory_order_relaxed);
    });
    res.allocations = scope.allocations();
    rt_done.store(true, std::memory_order_release);
  });
  // Off the RT thread: say once how the loop runs, in the log and in telemetry.
  while (!rt_started.load(std::memory_order_acquire)) std::this_thread::yield();
  if (res.status.degraded) std::fprintf(stderr, "poised: %s\n", res.status.message.c_str());
  TelemetryStatus ts = telemetry_status(res.status, cfg.rate_hz);
  if (out.publisher) out.publisher->set_status(ts);
  // While the loop runs, this thread watches the link: one line of health at start and
  // whenever it changes, and the link counters in the telemetry status, from the counters
  // the drivers publish lock-free (the RT thread is never asked for anything).
  {
#ifdef POISE_HAVE_HW
    std::unique_ptr<hw::LinkHealthMonitor> health;
    if (robot.hw) health = std::make_unique<hw::LinkHealthMonitor>(*robot.hw);
#endif
    std::vector<LinkCounter> counters;
    const auto poll_period = std::chrono::milliseconds(500);
    auto next_poll = std::chrono::steady_clock::now() + poll_period;
    while (!rt_done.load(std::memory_order_acquire)) {
      if (std::chrono::steady_clock::now() >= next_poll) {
        next_poll += poll_period;
        std::string health_text;
#ifdef POISE_HAVE_HW
        if (health) {
          std::string line;
          if (health->poll(line)) std::fprintf(stderr, "poised: %s\n", line.c_str());
          health_text = health->state();
        }
#endif
        counters.clear();
        if (robot.owner) robot.owner->link_counters(counters);
        if (out.publisher && !counters.empty()) {
          set_link_status(ts, counters, health_text);
          out.publisher->set_status(ts);
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  rt_thread.join();
  res.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  watchdog.stop();
  return res;
}

// Step 7: the report, and the exit code: 1 for every runtime failure, each said on stderr.
int report_run(const PoisedConfig& cfg, const RunOptions& o, Robot& robot,
               const rt::Pipeline& pipeline, const PushEventLog& events,
               const policy::TransitionLog& transitions, Outputs& out,
               const rt::FixedRateLoop& loop, const RunResult& res, bool record_ok,
               const std::vector<LinkCounter>& final_counters) {
  nlohmann::json report;
  report["driver"] = o.driver;
  report["config"] = cfg.file;
  report["controller"] = cfg.controller;
  report["estimator"] = cfg.estimator_kind;
  report["deterministic"] = o.deterministic;
  report["seed"] = robot.seed;
  rt::add_loop_report(report, loop.stats(), res.status, cfg.rate_hz);
  report["heap_allocations_in_loop"] = res.allocations;
  report["safe_mode_entries"] = pipeline.safety().entries();
  report["safe_mode_reasons"] = safe_reason_names(pipeline.safety().reasons_ever());
  report["driver_faults"] = driver_fault_names(pipeline.driver_faults());
  report["limiter"] = {{"position_clamps", pipeline.limiter().stats().position_clamps},
                       {"rate_clamps", pipeline.limiter().stats().rate_clamps},
                       {"non_finite", pipeline.limiter().stats().non_finite}};
  report["wall_s"] = res.wall_s;
  nlohmann::json tj = nlohmann::json::array();
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    const policy::TransitionEntry& e = transitions[i];
    tj.push_back({{"t_s", static_cast<double>(e.t_ns) * 1e-9},
                  {"from", to_string(e.from)},
                  {"to", to_string(e.to)},
                  {"reason", to_string(e.reason)}});
  }
  report["policy_transitions"] = tj;
  report["policy_transitions_dropped"] = transitions.dropped();
  std::vector<TruePush> truth;
  int exit_code = kExitOk;
#ifdef POISE_HAVE_SIM
  if (robot.sim) {
    add_sim_report(report, *robot.sim, truth);
    if (robot.sim->fault().active) {
      std::fprintf(stderr, "poised: the simulation became unstable at t = %.4f s: %s\n",
                   robot.sim->fault().t_s, robot.sim->fault().where.data());
      exit_code = kExitRuntime;
    }
  }
#endif
  if (pipeline.driver_faults() & kDriverFaultDeviceLost) {
    std::fprintf(stderr,
                 "poised: a device was lost for good at t = %.3f s (see the hardware "
                 "configuration's device_lost_after_ms); the run ended in the safe stance\n",
                 static_cast<double>(pipeline.first_fault_ns()) * 1e-9);
    exit_code = kExitRuntime;
  }
  add_events_report(report, events, truth);
  if (robot.faulty) {
    double fallen_t_s = -1;
#ifdef POISE_HAVE_SIM
    if (robot.sim && robot.sim->ground_truth().fallen) {
      fallen_t_s = robot.sim->ground_truth().fallen_t_s;
    }
#endif
    add_faults_report(report, *robot.faulty, fallen_t_s);
  }
  if (robot.replay) {
    report["replay"] = {{"input", o.input_path},
                        {"cycles", loop.stats().cycles},
                        {"output_mismatches", res.replay_mismatches},
                        {"first_mismatch_cycle", res.first_mismatch},
                        {"time_mismatches", robot.replay->time_mismatches()},
                        {"cut_short", !robot.replay->warning().empty()},
                        {"warning", robot.replay->warning()}};
    if (res.replay_mismatches > 0 || robot.replay->time_mismatches() > 0) {
      std::fprintf(stderr,
                   "poised: replay did not reproduce the recording: %llu of %llu cycles "
                   "differ (first: cycle %lld)\n",
                   static_cast<unsigned long long>(res.replay_mismatches),
                   static_cast<unsigned long long>(loop.stats().cycles),
                   static_cast<long long>(res.first_mismatch));
      exit_code = kExitRuntime;
    }
  }
  if (out.recorder) {
    const rt::RecorderStats rs = out.recorder->stats();
    report["record"] = {{"file", o.record_path},
                        {"written", rs.written},
                        {"dropped", out.recorder->dropped()},
                        {"write_errors", rs.write_errors},
                        {"records_lost", rs.records_lost},
                        {"error", rs.first_errno ? std::strerror(rs.first_errno) : ""},
                        {"flush_period_ms", cfg.record_flush_ms}};
    if (!record_ok) {
      std::fprintf(stderr,
                   "poised: writing the recording failed (%s): %llu write errors, %llu "
                   "records not stored; the file holds the %llu before and between\n",
                   std::strerror(rs.first_errno),
                   static_cast<unsigned long long>(rs.write_errors),
                   static_cast<unsigned long long>(rs.records_lost),
                   static_cast<unsigned long long>(rs.written));
      exit_code = kExitRuntime;
    }
  }
  if (!final_counters.empty()) report["link"] = link_report(final_counters);
  if (out.publisher) {
    const auto st = out.publisher->stats();
    const rt::RtStatus ts = out.publisher->thread_status();
    report["telemetry"] = {{"records_dropped", out.tel_records.dropped()},
                           {"events_dropped", res.telemetry_dropped_events},
                           {"samples_published", st.samples_published},
                           {"write_errors", st.write_errors},
                           {"thread_policy", ts.policy},
                           {"thread_priority", ts.priority}};
  }
  if (!o.report_path.empty()) {
    std::ofstream f(o.report_path);
    f << report.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "poised: cannot write the report to %s\n", o.report_path.c_str());
      return kExitRuntime;
    }
  }
  return exit_code;
}

// Start-up (everything that allocates), the loop, then the report.
int run(int argc, char** argv) {
  // Before any thread exists: the allocator's settings for locked memory (one arena, no
  // trimming, no mmap chunks; see rt_setup.hpp), and small stacks, since mlockall locks each
  // one whole.
  if (!rt::set_rt_malloc_options()) std::fprintf(stderr, "poised: cannot set malloc options\n");
  if (!rt::set_default_thread_stack()) std::fprintf(stderr, "poised: cannot set thread stacks\n");
  const CliArgs args(argc, argv,
                     {.valued = {"--config", "--driver", "--rate", "--duration", "--cycles",
                                 "--seed", "--push", "--controller", "--estimator", "--report",
                                 "--record", "--input", "--fault"},
                      .switches = {"--deterministic", "--no-telemetry"}});
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return kExitOk;
  }
  PoisedConfig cfg = load_poised_config(args.required("--config"));
  RunOptions opts = read_run_options(args, cfg);
  const auto model =
      std::make_shared<const model::RobotModel>(model::load_robot_model(cfg.robot));
  Robot robot = open_robot(cfg, opts, args, *model);
  Stages stages = make_stages(cfg, model);
  const rt::PipelineConfig pc = make_pipeline_config(cfg, *model, stages.ecfg,
                                                     stages.policy.joints);
  rt::MonotonicClock mono;
  rt::VirtualClock virt(robot.replay ? robot.replay->clock_start_ns() : 0);
  rt::LoopClock& clock = opts.deterministic ? static_cast<rt::LoopClock&>(virt) : mono;
  add_faults(cfg, opts, *model, pc, clock, robot);
  rt::Pipeline pipeline;
  pipeline.init(pc, *robot.io, *stages.estimator, *stages.controller, cfg.file);

  // Keep every non-RT thread (telemetry, recorder, watchdog, and Cyclone's own threads, which
  // inherit the affinity of the thread that creates them) off the RT thread's CPU.
  if (cfg.rt.cpu >= 0) rt::keep_off_cpu(cfg.rt.cpu);
  const std::unique_ptr<Outputs> outputs = open_outputs(cfg, opts, *model, robot.seed);
  const auto events = std::make_unique<PushEventLog>();
  const auto transitions = std::make_unique<policy::TransitionLog>();  // for the report

  const auto period_ns = static_cast<int64_t>(1e9 / cfg.rate_hz + 0.5);
  rt::FixedRateLoop loop(clock, period_ns);

  const RunResult result =
      run_loop(cfg, opts, robot, pipeline, *outputs, *events, *transitions, loop, virt,
               period_ns);
  if (outputs->publisher) outputs->publisher->stop();
  const bool record_ok = outputs->recorder ? outputs->recorder->stop() : true;
  std::vector<LinkCounter> final_counters;  // before deactivate: "connected" still says so
  if (robot.owner) robot.owner->link_counters(final_counters);
  robot.io->deactivate();
  return report_run(cfg, opts, robot, pipeline, *events, *transitions, *outputs, loop, result,
                    record_ok, final_counters);
}

}  // namespace

int main(int argc, char** argv) {
  return poise::run_program("poised", run, argc, argv);
}
