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
#include "policy/balance/policy_names.hpp"
#include "policy/balance/make_controller.hpp"
#include "policy/balance/transition_log.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/fixed_rate_loop.hpp"
#include "rt/pipeline/pipeline.hpp"
#include "rt/poised/pipeline_setup.hpp"
#include "rt/poised/poised_config.hpp"
#include "rt/poised/link_report.hpp"
#include "rt/poised/poised_report.hpp"
#include "rt/poised/telemetry_fill.hpp"
#include "rt/pipeline/recorder.hpp"
#include "rt/rt_setup.hpp"
#include "rt/timing_report.hpp"
#include "rt/watchdog.hpp"
#include "ipc/telemetry/telemetry_config.hpp"
#include "ipc/telemetry/telemetry_publisher.hpp"
#ifdef POISE_HAVE_SIM
#include "drivers/sim/sim_robot.hpp"
#endif
#ifdef POISE_HAVE_HW
#include "drivers/hw/hw_robot.hpp"
#include "drivers/hw/hw_robot_config.hpp"
#include "drivers/hw/link_health.hpp"
#endif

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
  --fault SPEC         inject a fault in the simulator, WHAT:KIND@T[+DUR][,sigma=X], e.g.
                       imu:nan@2+0.2, current_board:stuck@2+0.5, servo:r_knee:limp@2,
                       loop:overrun@2+0.03 (repeatable; see docs/faults.md)

Without real-time privileges (CAP_SYS_NICE, CAP_IPC_LOCK) the loop runs on the normal
scheduler and says so once. Exit codes: 0 ok, 1 runtime failure (e.g. the simulation became
unstable, a replay did not reproduce its outputs), 2 bad command line or configuration.
)";

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true, std::memory_order_relaxed); }

}  // namespace

int main(int argc, char** argv) {
  using namespace poise;
  // Before any thread exists: small stacks, since mlockall locks each one whole.
  if (!rt::set_default_thread_stack()) std::fprintf(stderr, "poised: cannot set thread stacks\n");
  try {
    CliArgs args(argc, argv,
                 {"--config", "--driver", "--rate", "--duration", "--cycles", "--seed", "--push",
                  "--controller", "--estimator", "--report", "--record", "--input", "--fault"},
                 {"--deterministic", "--no-telemetry"});
    if (args.help()) {
      std::fputs(kHelp, stdout);
      return kExitOk;
    }
    PoisedConfig cfg = load_poised_config(args.required("--config"));
    const std::string driver = args.str("--driver", "sim");
    if (driver != "sim" && driver != "hw" && driver != "replay") {
      throw ConfigError("command line", "--driver", "'" + driver + "': use sim, hw or replay");
    }
    cfg.rate_hz = args.real("--rate", cfg.rate_hz, rt::kMinRateHz, rt::kMaxRateHz);
    cfg.controller = args.str("--controller", cfg.controller);
    cfg.estimator_kind = args.str("--estimator", cfg.estimator_kind);
    if (cfg.estimator_kind != "current" && cfg.estimator_kind != "imu") {
      throw ConfigError("command line", "--estimator", "'" + cfg.estimator_kind +
                                                           "': use current or imu");
    }
    bool deterministic = args.has("--deterministic");
    const auto fault_texts = args.all("--fault");
    if (!fault_texts.empty() && driver != "sim") {
      throw ConfigError("command line", "--fault", "faults are injected in the simulator only");
    }
    if (args.has("--duration") && args.has("--cycles")) {
      throw ConfigError("command line", "--duration", "give --duration or --cycles, not both");
    }
    std::unique_ptr<ReplayRobot> replay;
    if (driver == "replay") {
      replay = std::make_unique<ReplayRobot>(args.required("--input"));
      if (!replay->warning().empty()) std::fprintf(stderr, "poised: %s\n", replay->warning().c_str());
      cfg.rate_hz = replay->header().rate_hz;  // a replay runs at the recorded rate
      deterministic = true;
    } else if (args.has("--input")) {
      throw ConfigError("command line", "--input", "only with --driver replay");
    }
    uint64_t cycles = 0;
    if (args.has("--duration")) {
      const double d = args.real("--duration", 0, 1e-3, 1e7);
      cycles = static_cast<uint64_t>(d * cfg.rate_hz + 0.5);
    }
    cycles = static_cast<uint64_t>(args.integer("--cycles", static_cast<int64_t>(cycles), 1,
                                                INT64_MAX));
    if (replay && (cycles == 0 || cycles > replay->cycles())) cycles = replay->cycles();
    const double duration_s = static_cast<double>(cycles) / cfg.rate_hz;
    const auto pushes = args.all("--push");
    if (!pushes.empty() && driver != "sim") {
      throw ConfigError("command line", "--push", "pushes are injected in the simulator only");
    }

    // The robot, its model and the stages. Everything allocates here, never later.
    auto model = std::make_shared<const model::RobotModel>(model::load_robot_model(cfg.robot));
    std::vector<faults::FaultSpec> fault_specs;
    {
      std::vector<std::string> joint_names;
      for (const auto& j : model->joints) joint_names.push_back(j.short_name);
      for (const auto& text : fault_texts) {
        fault_specs.push_back(faults::parse_fault_spec(text, joint_names));
        if (cycles > 0) faults::check_fault_in_run(fault_specs.back(), duration_s);
      }
    }
    std::unique_ptr<RobotIo> io_owner;
    RobotIo* io = nullptr;
#ifdef POISE_HAVE_SIM
    sim::SimRobot* simbot = nullptr;
#endif
#ifdef POISE_HAVE_HW
    hw::HwRobot* hwbot = nullptr;
#endif
    uint64_t seed = 0;
    if (driver == "sim") {
#ifdef POISE_HAVE_SIM
      if (cfg.sim.empty()) throw ConfigError(cfg.file, "sim", "is needed for --driver sim");
      sim::SimConfig sc = sim::load_sim_config(cfg.sim);
      sc.mode = deterministic ? sim::SimMode::kLockstep : sim::SimMode::kRealTime;
      sc.seed = static_cast<uint64_t>(
          args.integer("--seed", static_cast<int64_t>(sc.seed), 0, INT64_MAX));
      seed = sc.seed;
      auto s = std::make_unique<sim::SimRobot>(sc);
      for (const auto& text : pushes) {
        const sim::PushSpec p = sim::parse_push_spec(text);
        if (cycles > 0) sim::check_push_in_run(p, duration_s);
        s->schedule_push(p);
      }
      simbot = s.get();
      io_owner = std::move(s);
#else
      throw ConfigError("command line", "--driver", "sim: this build has no simulator "
                                                    "(configured with POISE_WITH_SIM=OFF)");
#endif
    } else if (driver == "hw") {
#ifdef POISE_HAVE_HW
      if (cfg.hw.empty()) throw ConfigError(cfg.file, "hw", "is needed for --driver hw");
      auto h = std::make_unique<hw::HwRobot>(hw::load_hw_robot_config(cfg.hw, *model));
      hwbot = h.get();
      io_owner = std::move(h);
#else
      throw ConfigError("command line", "--driver", "hw: this build has no hardware drivers");
#endif
    } else {
      io = replay.get();
    }
    if (!io) io = io_owner.get();

    std::unique_ptr<EstimatorStage> estimator;
    if (cfg.estimator.empty()) throw ConfigError(cfg.file, "estimator", "is missing");
    const est::EstimatorConfig ecfg = est::load_estimator_config(cfg.estimator);
    if (cfg.estimator_kind == "current") {
      auto e = std::make_unique<est::PushEstimator>();
      e->init(ecfg, model);
      estimator = std::move(e);
    } else {
      auto e = std::make_unique<est::ImuOnlyDetector>();
      e->init(ecfg);
      estimator = std::move(e);
    }
    if (cfg.policy.empty()) throw ConfigError(cfg.file, "policy", "is missing");
    const policy::PolicySetup ps = policy::load_policy_setup(cfg.policy);
    std::unique_ptr<PolicyStage> controller =
        policy::make_controller(cfg.controller, ps.joints, ps.table, ps.cfg, &*ps.robot);

    const rt::PipelineConfig pc = make_pipeline_config(cfg, *model, ecfg, ps.joints);
    rt::MonotonicClock mono;
    rt::VirtualClock virt(replay ? replay->clock_start_ns() : 0);
    rt::LoopClock& clock = deterministic ? static_cast<rt::LoopClock&>(virt) : mono;
    // Faults sit between the simulated robot and the pipeline, where a real board's would.
    std::unique_ptr<faults::FaultyRobot> faulty;
    if (!fault_specs.empty()) {
      const faults::FaultTiming ft = fault_timing(cfg, *model, pc.channels.max_counts);
      LimpServos* limp = nullptr;
#ifdef POISE_HAVE_SIM
      limp = simbot;
#endif
      faulty = std::make_unique<faults::FaultyRobot>(*io, fault_specs, ft, seed,
                                                     limp, &clock);
      io = faulty.get();
    }
    rt::Pipeline pipeline;
    pipeline.init(pc, *io, *estimator, *controller, cfg.file);

    // Keep every non-RT thread (telemetry, recorder, watchdog, and Cyclone's own threads, which
    // inherit the affinity of the thread that creates them) off the RT thread's CPU.
    if (cfg.rt.cpu >= 0) rt::keep_off_cpu(cfg.rt.cpu);

    // Rings to the non-RT threads.
    rt::SpscRing<TelemetryRecord> tel_records(static_cast<std::size_t>(cfg.telemetry_ring));
    rt::SpscRing<TelemetryEvent> tel_events(256);
    std::unique_ptr<TelemetryPublisher> publisher;
    const bool telemetry = !args.has("--no-telemetry") && !cfg.telemetry.empty();
    if (telemetry) {
      // The names label every sample from the first: the URDF's joint names (ROS 2 tools
      // match them against the URDF), the short labels for people, the channels'.
      TelemetryNames names;
      for (const auto& j : model->joints) {
        names.joint_names.push_back(j.name);
        names.joint_labels.push_back(j.short_name);
      }
      for (const auto& c : model->current_channels) {
        names.channel_names.push_back(model->joints[c.joint].short_name);
      }
      publisher = std::make_unique<TelemetryPublisher>(load_telemetry_config(cfg.telemetry),
                                                       names, tel_records, tel_events);
    }
    std::unique_ptr<rt::Recorder> recorder;
    if (args.has("--record")) {
      rt::RecordingHeader h;
      h.rate_hz = cfg.rate_hz;
      h.seed = seed;
      h.n_joints = static_cast<uint32_t>(model->nq());
      h.n_channels = static_cast<uint32_t>(model->current_channels.size());
      std::snprintf(h.driver, sizeof h.driver, "%s", driver.c_str());
      std::snprintf(h.config, sizeof h.config, "%s", cfg.file.c_str());
      recorder = std::make_unique<rt::Recorder>(args.str("--record", ""), h,
                                                static_cast<std::size_t>(cfg.record_ring),
                                                std::chrono::milliseconds(cfg.record_flush_ms));
    }

    const auto period_ns = static_cast<int64_t>(1e9 / cfg.rate_hz + 0.5);
    rt::FixedRateLoop loop(clock, period_ns);
    rt::Watchdog watchdog([&] { return loop.completed_cycles(); });

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    // Telemetry first (and, if asked, its readers), then the robot.
    if (publisher) {
      publisher->start();
      const uint32_t wait_ms = publisher->config().wait_for_readers_ms;
      if (wait_ms > 0 && !publisher->wait_for_readers(std::chrono::milliseconds(wait_ms),
                                                      publisher->published_topics())) {
        std::fprintf(stderr, "poised: no reader on every telemetry topic after %u ms, running\n",
                     wait_ms);
      }
    }
    io->activate();
    if (recorder) recorder->start();
    watchdog.start();

    rt::RtStatus status;
    std::atomic<bool> rt_started{false};  // status is set: tell the log and telemetry
    std::atomic<bool> rt_done{false};
    uint64_t allocations = 0;
    uint64_t replay_mismatches = 0;
    int64_t first_mismatch = -1;
    uint64_t telemetry_dropped_events = 0;
    policy::TransitionLog transitions;  // the policy's state changes, for the report
    const auto wall_start = std::chrono::steady_clock::now();

    std::thread rt_thread([&] {
      status = rt::apply_rt_config(cfg.rt);
      rt_started.store(true, std::memory_order_release);
      rt::CycleRecord rec;
      TelemetryRecord tr;
      TelemetryFill fill;
      std::array<TelemetryEvent, TelemetryFill::kMaxEvents> tel_cycle_events{};
      uint64_t overruns_seen = 0;
      rt::AllocScope scope;  // after start-up, nothing may allocate
      loop.run(cycles, [&](const rt::CycleInfo& c) {
        // Padding too: recordings are compared byte for byte.
        std::memset(static_cast<void*>(&rec), 0, sizeof rec);
        const bool overran = loop.stats().overruns != overruns_seen;
        overruns_seen = loop.stats().overruns;
        pipeline.step(c, overran, rec);
        transitions.record(rec.pol);
        if (faulty) faulty->observe(rec.t_ns, rec.safe_reasons, rec.health, overran);
        if (replay) {
          const rt::CycleRecord& want = replay->current();
          if (std::memcmp(reinterpret_cast<const char*>(&rec) + rt::kCycleRecordOutputOffset,
                          reinterpret_cast<const char*>(&want) + rt::kCycleRecordOutputOffset,
                          sizeof rec - rt::kCycleRecordOutputOffset) != 0) {
            if (first_mismatch < 0) first_mismatch = static_cast<int64_t>(c.index);
            ++replay_mismatches;
          }
          // The recorded run missed deadlines here (an overrun): take this cycle as long, so
          // that the loop skips the same deadlines and counts the same overrun.
          const int64_t next = replay->next_t_ns();
          if (next > c.deadline_ns + period_ns) virt.advance(next - period_ns + 1 - virt.now_ns());
        }
        if (recorder) {
          if (deterministic) {
            recorder->push_or_wait(rec);
          } else {
            (void)recorder->push(rec);  // a full ring is counted as dropped
          }
        }
        if (publisher) {
          fill.record(rec, c, loop.stats(), pipeline.safety().reasons(), tr);
          (void)tel_records.try_push(tr);  // the ring counts drops
          const int n = fill.events(rec, tel_cycle_events);
          for (int k = 0; k < n; ++k) {
            if (!tel_events.try_push(tel_cycle_events[static_cast<std::size_t>(k)])) {
              ++telemetry_dropped_events;
            }
          }
        }
        if (rec.in.fault & (kDriverFaultSimUnstable | kDriverFaultEndOfInput)) return false;
        return !g_stop.load(std::memory_order_relaxed);
      });
      allocations = scope.allocations();
      rt_done.store(true, std::memory_order_release);
    });
    // Off the RT thread: say once how the loop runs, in the log and in telemetry.
    while (!rt_started.load(std::memory_order_acquire)) std::this_thread::yield();
    if (status.degraded) std::fprintf(stderr, "poised: %s\n", status.message.c_str());
    TelemetryStatus ts;
    if (publisher) {
      ts.realtime = status.policy == "SCHED_FIFO" && !status.degraded;
      ts.sched_policy = status.policy;
      ts.priority = status.priority;
      ts.cpu = status.cpu;
      ts.mlocked = status.mlocked;
      ts.rate_hz = cfg.rate_hz;
      ts.message = status.degraded ? status.message : "real-time privileges granted";
      publisher->set_status(ts);
    }
    // While the loop runs, this thread watches the link: one line of health at start and
    // whenever it changes, and the link counters in the telemetry status, from the counters
    // the drivers publish lock-free (the RT thread is never asked for anything).
    {
#ifdef POISE_HAVE_HW
      std::unique_ptr<hw::LinkHealthMonitor> health;
      if (hwbot) health = std::make_unique<hw::LinkHealthMonitor>(*hwbot);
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
          if (io_owner) io_owner->link_counters(counters);
          if (publisher && !counters.empty()) {
            set_link_status(ts, counters, health_text);
            publisher->set_status(ts);
          }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    rt_thread.join();
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    watchdog.stop();
    if (publisher) publisher->stop();
    bool record_ok = true;
    if (recorder) record_ok = recorder->stop();
    std::vector<LinkCounter> final_counters;  // before deactivate: "connected" still says so
    if (io_owner) io_owner->link_counters(final_counters);
    io->deactivate();

    // The report.
    nlohmann::json report;
    report["driver"] = driver;
    report["config"] = cfg.file;
    report["controller"] = cfg.controller;
    report["estimator"] = cfg.estimator_kind;
    report["deterministic"] = deterministic;
    report["seed"] = seed;
    rt::add_loop_report(report, loop.stats(), status, cfg.rate_hz);
    report["heap_allocations_in_loop"] = allocations;
    report["safe_mode_entries"] = pipeline.safety().entries();
    report["safe_mode_reasons"] = safe_reason_names(pipeline.safety().reasons_ever());
    report["limiter"] = {{"position_clamps", pipeline.limiter().stats().position_clamps},
                         {"rate_clamps", pipeline.limiter().stats().rate_clamps},
                         {"non_finite", pipeline.limiter().stats().non_finite}};
    report["wall_s"] = wall_s;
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
    if (simbot) {
      add_sim_report(report, *simbot, truth);
      if (simbot->fault().active) {
        std::fprintf(stderr, "poised: the simulation became unstable at t = %.4f s: %s\n",
                     simbot->fault().t_s, simbot->fault().where.data());
        exit_code = kExitRuntime;
      }
    }
#endif
    add_events_report(report, pipeline, truth);
    if (faulty) {
      double fallen_t_s = -1;
#ifdef POISE_HAVE_SIM
      if (simbot && simbot->ground_truth().fallen) fallen_t_s = simbot->ground_truth().fallen_t_s;
#endif
      add_faults_report(report, *faulty, fallen_t_s);
    }
    if (replay) {
      report["replay"] = {{"input", args.str("--input", "")},
                          {"cycles", loop.stats().cycles},
                          {"output_mismatches", replay_mismatches},
                          {"first_mismatch_cycle", first_mismatch},
                          {"time_mismatches", replay->time_mismatches()},
                          {"cut_short", !replay->warning().empty()},
                          {"warning", replay->warning()}};
      if (replay_mismatches > 0 || replay->time_mismatches() > 0) {
        std::fprintf(stderr,
                     "poised: replay did not reproduce the recording: %llu of %llu cycles "
                     "differ (first: cycle %lld)\n",
                     static_cast<unsigned long long>(replay_mismatches),
                     static_cast<unsigned long long>(loop.stats().cycles),
                     static_cast<long long>(first_mismatch));
        exit_code = kExitRuntime;
      }
    }
    if (recorder) {
      const rt::RecorderStats rs = recorder->stats();
      report["record"] = {{"file", args.str("--record", "")},
                          {"written", rs.written},
                          {"dropped", recorder->dropped()},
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
    if (publisher) {
      const auto st = publisher->stats();
      report["telemetry"] = {{"records_dropped", tel_records.dropped()},
                             {"events_dropped", telemetry_dropped_events},
                             {"samples_published", st.samples_published},
                             {"write_errors", st.write_errors}};
    }
    if (args.has("--report")) {
      const std::string path = args.str("--report", "");
      std::ofstream out(path);
      out << report.dump(2) << "\n";
      if (!out) {
        std::fprintf(stderr, "poised: cannot write the report to %s\n", path.c_str());
        return kExitRuntime;
      }
    }
    return exit_code;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "poised: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "poised: %s\n", e.what());
    return kExitRuntime;
  }
}
