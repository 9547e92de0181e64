// poise-timing: the loop machinery alone (RT start-up, absolute-deadline loop, histograms,
// allocation counting) with a fixed synthetic workload, reporting the same timing fields that
// poised reports. Used to compare against cyclictest on the same machine in the same run.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "rt/alloc_counter.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/fixed_rate_loop.hpp"
#include "rt/rt_setup.hpp"
#include "rt/timing_report.hpp"
#include "tools/timing/synthetic_workload.hpp"

namespace {

constexpr const char* kHelp = R"(usage: poise-timing --rate HZ --duration S --json OUT [options]

Runs poise's real-time loop with a fixed synthetic workload and reports its timing.

  --rate HZ          loop rate, 50..2000 Hz (required)
  --duration S       run time in seconds, > 0 (required)
  --json OUT         write the JSON report here (required; '-' for stdout)
  --priority P       SCHED_FIFO priority 1..99 (default 80; 0 = normal scheduler)
  --cpu N            pin the loop thread to CPU N (default: not pinned)
  --workload N       synthetic work per cycle, in 13x13 mat-vec iterations (default 100)
  --no-mlock         do not lock memory
  --virtual          step a virtual clock instead of sleeping (deterministic; no real timing)

Without CAP_SYS_NICE / CAP_IPC_LOCK the loop runs on the normal scheduler and says so.
Exit codes: 0 ok, 1 runtime failure, 2 bad command line.
)";

int run(int argc, char** argv) {
  using namespace poise;
  // Before any thread exists, as poised does (rt_setup.hpp).
  if (!rt::set_rt_malloc_options()) {
    std::fprintf(stderr, "poise-timing: cannot set malloc options\n");
  }
  CliArgs args(argc, argv,
               {.valued = {"--rate", "--duration", "--json", "--priority", "--cpu", "--workload"},
                .switches = {"--no-mlock", "--virtual"}});
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return kExitOk;
  }
  const double rate_hz = args.real("--rate", 0, rt::kMinRateHz, rt::kMaxRateHz);
  if (!args.has("--rate")) throw ConfigError("command line", "--rate", "is required");
  const double duration_s = args.real("--duration", 0, 1e-3, 86400.0);
  if (!args.has("--duration")) throw ConfigError("command line", "--duration", "is required");
  const std::string json_path = args.required("--json");
  rt::RtConfig rtc;
  rtc.priority = static_cast<int>(args.integer("--priority", 80, 0, 1 << 20));
  rtc.cpu = static_cast<int>(args.integer("--cpu", -1, -1, 1 << 20));
  rtc.lock_memory = !args.has("--no-mlock");
  rt::validate_rt_config(rtc, "command line");
  const int workload = static_cast<int>(args.integer("--workload", 100, 0, 1'000'000));
  const bool virtual_time = args.has("--virtual");

  const auto period_ns = static_cast<int64_t>(1e9 / rate_hz + 0.5);
  const auto cycles = static_cast<uint64_t>(duration_s * rate_hz + 0.5);

  rt::MonotonicClock mono;
  rt::VirtualClock virt;
  rt::LoopClock& clock = virtual_time ? static_cast<rt::LoopClock&>(virt) : mono;
  rt::FixedRateLoop loop(clock, period_ns);
  tools::SyntheticWorkload work(workload);
  rt::RtStatus status;
  uint64_t allocations = 0;
  double sink = 0;

  std::thread rt_thread([&] {
    status = rt::apply_rt_config(rtc);
    rt::AllocScope scope;  // everything after start-up counts
    loop.run(cycles, [&](const rt::CycleInfo&) {
      sink += work.step();
      return true;
    });
    allocations = scope.allocations();
  });
  rt_thread.join();
  if (status.degraded) std::fprintf(stderr, "poise-timing: %s\n", status.message.c_str());

  nlohmann::json report;
  report["tool"] = "poise-timing";
  report["duration_s"] = duration_s;
  report["virtual_clock"] = virtual_time;
  report["workload_iterations"] = workload;
  rt::add_loop_report(report, loop.stats(), status, rate_hz);
  report["heap_allocations_in_loop"] = allocations;
  report["checksum"] = sink;
  if (json_path == "-") {
    std::cout << report.dump(2) << "\n";
  } else {
    std::ofstream out(json_path);
    if (!out) throw ConfigError(json_path, "--json", "cannot open for writing");
    out << report.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "poise-timing: writing %s failed\n", json_path.c_str());
      return kExitRuntime;
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return poise::run_program("poise-timing", run, argc, argv);
}
