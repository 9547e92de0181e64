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

#include "ipc/telemetry/dds_error.hpp"
#include "ipc/telemetry/telemetry_config.hpp"
#include "ipc/telemetry/telemetry_publisher.hpp"
#include "rt/config_error.hpp"
#include "tools/monitor/cli_number.hpp"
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

Options parse(int argc, char** argv) {
  using poise::cli::parse_double;
  using poise::cli::parse_uint;
  Options o;
  double duration_s = -1.0;
  bool cycles_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw poise::ConfigError("command line", a, "needs a value");
      return argv[++i];
    };
    if (a == "--rate") {
      o.rate_hz = parse_double(a, value(), 1.0, 100000.0);
    } else if (a == "--duration") {
      duration_s = parse_double(a, value(), 0.001, 86400.0);
    } else if (a == "--cycles") {
      o.cycles = parse_uint(a, value(), 1, uint64_t{100000000});
      cycles_set = true;
    } else if (a == "--config") {
      o.config_file = value();
    } else if (a == "--domain") {
      o.domain_id = static_cast<uint32_t>(parse_uint(a, value(), 0, 232));
      o.domain_set = true;
    } else if (a == "--dds-config") {
      o.dds_config = value();
    } else if (a == "--ring") {
      o.ring = parse_uint(a, value(), 2, uint64_t{1} << 24);
    } else if (a == "--events-every") {
      o.events_every = parse_uint(a, value(), 0, uint64_t{1} << 40);
    } else if (a == "--wait-subscriber") {
      o.wait_subscriber_s = parse_double(a, value(), 0.0, 3600.0);
    } else if (a == "--wait-topics") {
      const std::string list = value();
      std::size_t start = 0;
      while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string name = list.substr(start, comma - start);
        start = comma + 1;
        if (name.empty()) continue;
        const auto id = poise::topic_from_short_name(name);
        if (!id) throw poise::ConfigError("command line", a, "unknown topic '" + name + "'");
        o.wait_topics.push_back(*id);
      }
    } else if (a == "--no-telemetry") {
      o.no_telemetry = true;
    } else if (a == "--linger") {
      o.linger_s = parse_double(a, value(), 0.0, 3600.0);
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(poise::kExitOk);
    } else {
      throw poise::ConfigError("command line", a, "unknown flag");
    }
  }
  if (duration_s > 0 && cycles_set) {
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

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const poise::ConfigError& e) {
    std::cerr << "poise-telemetry-demo: " << e.what() << "\n" << kUsage;
    return poise::kExitBadInput;
  } catch (const poise::DdsError& e) {
    std::cerr << "poise-telemetry-demo: " << e.what() << "\n";
    return poise::kExitRuntime;
  }
}
