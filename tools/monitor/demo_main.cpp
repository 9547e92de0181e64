// poise-telemetry-demo: a fake 1 kHz control loop that fills the telemetry ring exactly as
// poised's RT thread does (one TelemetryRecord per cycle, events now and then) and publishes
// it with TelemetryPublisher. Used to measure the telemetry path without the controller, and
// as the producer process of the cross-process tests.
//
//   poise-telemetry-demo [--rate HZ] [--duration S | --cycles N] [--config FILE]
//                        [--domain N] [--dds-config FILE] [--ring N] [--events-every N]
//                        [--wait-subscriber S] [--wait-topics T,T...] [--linger S]
//                        [--no-telemetry]
// Prints one JSON line: the loop's wake-up latency percentiles, overruns and the telemetry
// path's counts (ring drops, samples published).

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ipc/telemetry/telemetry_config.hpp"
#include "ipc/telemetry/telemetry_publisher.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/monitor/demo_record.hpp"

namespace {

struct Options {
  double rate_hz = 1000.0;
  uint64_t cycles = 5000;
  std::string config_file;
  bool domain_set = false;
  uint32_t domain_id = 0;
  std::string dds_config;
  uint64_t ring = 4096;
  uint64_t events_every = 1000;
  double wait_subscriber_s = 0.0;
  std::vector<poise::TopicId> wait_topics;  // empty: every native topic
  double linger_s = 0.0;
  bool no_telemetry = false;  // the same loop without publisher or rings: the baseline
};

const char* kUsage =
    "usage: poise-telemetry-demo [--rate HZ] [--duration S | --cycles N] [--config FILE]\n"
    "                            [--domain N] [--dds-config FILE] [--ring N]\n"
    "                            [--events-every N] [--wait-subscriber S]\n"
    "                            [--wait-topics T,T...] [--linger S] [--no-telemetry]\n";

// Options; nullopt for --help (the usage is printed).
std::optional<Options> parse(int argc, char** argv) {
  const poise::CliArgs a(argc, argv,
                         {.valued = {"--rate", "--duration", "--cycles", "--config", "--domain",
                                     "--dds-config", "--ring", "--events-every",
                                     "--wait-subscriber", "--wait-topics", "--linger"},
                          .switches = {"--no-telemetry"}});
  if (a.help()) {
    std::cout << kUsage;
    return std::nullopt;
  }
  Options o;
  o.rate_hz = a.real("--rate", o.rate_hz, 1.0, 100000.0);
  const double duration_s = a.real("--duration", -1.0, 0.001, 86400.0);
  o.cycles = static_cast<uint64_t>(
      a.integer("--cycles", static_cast<int64_t>(o.cycles), 1, int64_t{100000000}));
  o.config_file = a.str("--config", "");
  o.domain_set = a.has("--domain");
  o.domain_id = static_cast<uint32_t>(a.integer("--domain", 0, 0, 232));
  o.dds_config = a.str("--dds-config", "");
  o.ring = static_cast<uint64_t>(a.integer("--ring", static_cast<int64_t>(o.ring), 2,
                                           int64_t{1} << 24));
  o.events_every = static_cast<uint64_t>(
      a.integer("--events-every", static_cast<int64_t>(o.events_every), 0, int64_t{1} << 40));
  o.wait_subscriber_s = a.real("--wait-subscriber", 0.0, 0.0, 3600.0);
  for (const std::string& name : a.list("--wait-topics")) {
    const auto id = poise::topic_from_short_name(name);
    if (!id) throw poise::ConfigError("command line", "--wait-topics", "unknown topic '" + name + "'");
    o.wait_topics.push_back(*id);
  }
  o.no_telemetry = a.has("--no-telemetry");
  o.linger_s = a.real("--linger", 0.0, 0.0, 3600.0);
  if (duration_s > 0 && a.has("--cycles")) {
    throw poise::ConfigError("command line", "--duration", "give --duration or --cycles, not both");
  }
  if (duration_s > 0) o.cycles = static_cast<uint64_t>(duration_s * o.rate_hz + 0.5);
  // The latency record is sized to the run (8 bytes a cycle).
  if (o.cycles < 1 || o.cycles > uint64_t{100000000}) {
    throw poise::ConfigError("command line", "--duration", "the run must have 1 to 1e8 cycles");
  }
  return o;
}

int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

timespec to_timespec(int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}

int run(const Options& o) {
  poise::TelemetryConfig config;
  if (!o.config_file.empty()) config = poise::load_telemetry_config(o.config_file);
  if (o.domain_set) config.domain_id = o.domain_id;
  if (!o.dds_config.empty()) config.dds_config = o.dds_config;

  poise::rt::SpscRing<poise::TelemetryRecord> records(o.ring);
  poise::rt::SpscRing<poise::TelemetryEvent> events(256);
  std::optional<poise::TelemetryPublisher> publisher;
  if (!o.no_telemetry) {
    poise::TelemetryNames names;
    for (int j = 0; j < poise::demo::kDemoJoints; ++j) {
      names.joint_names.push_back(std::string("demo_joint_").append(std::to_string(j)));
      names.joint_labels.push_back(std::string("J").append(std::to_string(j)));
    }
    for (int c = 0; c < poise::demo::kDemoChannels; ++c) {
      names.channel_names.push_back(std::string("ch").append(std::to_string(c)));
    }
    publisher.emplace(config, names, records, events);
    poise::TelemetryStatus status;
    status.realtime = false;
    status.rate_hz = o.rate_hz;
    status.message = "poise-telemetry-demo: fake loop, normal scheduler";
    publisher->set_status(status);
    publisher->start();
    if (o.wait_subscriber_s > 0 &&
        !publisher->wait_for_readers(
            std::chrono::milliseconds(static_cast<int64_t>(o.wait_subscriber_s * 1000.0)),
            o.wait_topics)) {
      std::cerr << "poise-telemetry-demo: no subscriber after " << o.wait_subscriber_s
                << " s, running anyway\n";
    }
  }
  // Sized before the loop: the loop itself allocates nothing.
  std::vector<int64_t> wake_latency_ns(static_cast<std::size_t>(o.cycles));

  // The fake RT loop: absolute deadlines, one record per cycle, never blocks on telemetry.
  const auto period_ns = static_cast<int64_t>(1e9 / o.rate_hz);
  int64_t deadline = now_ns() + period_ns;
  int64_t prev_wake = deadline - period_ns;
  uint64_t overruns = 0;
  poise::TelemetryRecord r;
  poise::TelemetryEvent e;
  for (uint64_t cycle = 0; cycle < o.cycles; ++cycle) {
    const timespec ts = to_timespec(deadline);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    const int64_t wake = now_ns();
    poise::demo::make_demo_record(cycle, deadline, r);
    r.wake_latency_ns = wake - deadline;
    wake_latency_ns[cycle] = r.wake_latency_ns;
    r.loop_period_ns = wake - prev_wake;
    r.overruns = overruns;
    if (!o.no_telemetry && o.events_every > 0 && cycle % o.events_every == 0) {
      poise::demo::make_demo_event(cycle, deadline, e);
      (void)events.try_push(e);  // a full ring is counted by the ring itself
    }
    r.compute_ns = now_ns() - wake;
    if (!o.no_telemetry) (void)records.try_push(r);
    prev_wake = wake;
    deadline += period_ns;
    if (now_ns() > deadline) ++overruns;
  }

  if (o.linger_s > 0) {
    std::this_thread::sleep_for(
        std::chrono::milliseconds(static_cast<int64_t>(o.linger_s * 1000.0)));
  }
  poise::TelemetryPublisherStats s;
  if (publisher) {
    publisher->stop();
    s = publisher->stats();
  }
  std::sort(wake_latency_ns.begin(), wake_latency_ns.end());
  auto pct_us = [&](double p) {
    const auto i = static_cast<std::size_t>(p * static_cast<double>(wake_latency_ns.size() - 1));
    return static_cast<double>(wake_latency_ns[i]) / 1e3;
  };
  std::printf(
      "{\"cycles\": %llu, \"rate_hz\": %.1f, \"telemetry\": %s, "
      "\"wake_latency_us\": {\"p50\": %.1f, \"p99\": %.1f, \"p999\": %.1f, \"max\": %.1f}, "
      "\"overruns\": %llu, \"ring_drops\": %llu, \"event_drops\": %llu, "
      "\"records_popped\": %llu, \"samples_published\": %llu, \"events_published\": %llu, "
      "\"write_errors\": %llu}\n",
      static_cast<unsigned long long>(o.cycles), o.rate_hz, o.no_telemetry ? "false" : "true",
      pct_us(0.5), pct_us(0.99), pct_us(0.999), pct_us(1.0),
      static_cast<unsigned long long>(overruns),
      static_cast<unsigned long long>(o.no_telemetry ? 0 : records.dropped()),
      static_cast<unsigned long long>(o.no_telemetry ? 0 : events.dropped()),
      static_cast<unsigned long long>(s.records_popped),
      static_cast<unsigned long long>(s.samples_published),
      static_cast<unsigned long long>(s.events_published),
      static_cast<unsigned long long>(s.write_errors));
  return poise::kExitOk;
}

int run_cli(int argc, char** argv) {
  const std::optional<Options> o = parse(argc, argv);
  return o ? run(*o) : poise::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return poise::run_program("poise-telemetry-demo", run_cli, argc, argv);
}
