// poise-monitor: a telemetry subscriber in its own process. A live view of the controller
// (redrawn a few times a second on a terminal, plain periodic lines otherwise), optional CSV
// recording of the per-cycle topics, labels typed live while poised records (--labels), and a
// summary of what arrived and what was lost.

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_event.hpp"
#include "ipc/telemetry/telemetry_subscriber.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/monitor/cycle_csv_writer.hpp"
#include "tools/monitor/live_labels.hpp"
#include "tools/monitor/monitor_options.hpp"
#include "tools/monitor/monitor_state.hpp"
#include "tools/monitor/monitor_view.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int run(const poise::MonitorOptions& o) {
  poise::SubscriberConfig sc;
  if (o.domain_set) sc.domain_id = o.domain_id;
  sc.dds_config = o.dds_config;
  sc.topic_prefix = o.prefix;
  sc.ros_ns = o.ros_ns;
  sc.topics = o.topics;
  // Waiting for the publisher's final status needs the status topic.
  if (o.until_stop && !sc.topics.empty() &&
      std::find(sc.topics.begin(), sc.topics.end(), poise::TopicId::kStatus) == sc.topics.end()) {
    sc.topics.push_back(poise::TopicId::kStatus);
  }
  poise::TelemetrySubscriber sub(sc);

  std::vector<poise::TopicId> subscribed;
  for (poise::TopicId id : poise::kAllTopics) {
    if (sub.subscribed(id)) subscribed.push_back(id);
  }
  std::unique_ptr<poise::CycleCsvWriter> csv;
  if (!o.csv_file.empty()) csv = std::make_unique<poise::CycleCsvWriter>(o.csv_file, subscribed);

  // Before subscribing: a labels file that is not one is bad input (exit 2).
  std::unique_ptr<poise::LiveLabeller> labeller;
  if (!o.labels_file.empty()) {
    labeller = std::make_unique<poise::LiveLabeller>(o.labels_file, o.recording);
    std::printf("labels: type 'REGION FROM [N_M]' (e.g. R1 front 5), Enter as you push; %zu in %s\n",
                labeller->labels().size(), o.labels_file.c_str());
    std::fflush(stdout);
  }
  bool stdin_open = labeller != nullptr;
  std::string typed;  // stdin's bytes since the last newline

  poise::MonitorState state;
  poise::SubscriberHandlers h;
  poise::CycleCsvWriter* w = csv.get();
  h.currents = [&](const poise_telemetry_Currents& s) {
    state.currents = s;
    state.have_currents = true;
    state.on_sample_time(s.t_ns);
    if (w) w->add(s);
  };
  h.commands = [&](const poise_telemetry_Commands& s) {
    state.commands = s;
    state.have_commands = true;
    state.on_sample_time(s.t_ns);
    if (w) w->add(s);
  };
  h.imu = [&](const poise_telemetry_Imu& s) {
    state.imu = s;
    state.have_imu = true;
    state.on_sample_time(s.t_ns);
    if (w) w->add(s);
  };
  h.estimates = [&](const poise_telemetry_Estimates& s) {
    state.estimates = s;
    state.have_estimates = true;
    state.on_sample_time(s.t_ns);
    if (w) w->add(s);
  };
  h.state = [&](const poise_telemetry_State& s) {
    state.state = s;
    state.have_state = true;
    state.on_sample_time(s.t_ns);
    if (w) w->add(s);
  };
  h.timing = [&](const poise_telemetry_Timing& s) {
    state.on_timing(s);
    state.on_sample_time(s.t_ns);
    if (w) w->add(s);
  };
  h.decoded_event = [&](const poise::TelemetryEvent& e) {
    state.on_event(e);
    // Events are rare and matter: in plain mode each gets its own line.
    if (o.plain || !isatty(STDOUT_FILENO)) {
      static const std::vector<std::string> kNoNames;
      const auto& names = state.status ? state.status->safe_reason_names : kNoNames;
      std::printf("event %s\n", poise::describe_event(e, names).c_str());
    }
  };
  h.decoded_status = [&](const poise::ReceivedStatus& s) { state.on_status(s); };
  sub.set_handlers(std::move(h));

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tty = !o.plain && isatty(STDOUT_FILENO);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  // On a terminal the screen is redrawn at the refresh rate; a log gets a line a second.
  const auto refresh = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(tty ? 1.0 / o.refresh_hz : 1.0));
  auto next_refresh = start + refresh;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };

  while (g_stop == 0 && (o.duration_s <= 0 || elapsed() < o.duration_s) &&
         !(o.until_stop && state.status && state.status->final_status)) {
    sub.poll(std::chrono::milliseconds(20));
    if (csv) csv->write_ready();
    // A typed line is stamped with the latest sample's loop time as it arrives, so the poll
    // above (at most 20 ms) bounds how late the stamp can be.
    while (stdin_open) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0) break;
      char buf[256];
      const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
      if (n <= 0) {
        stdin_open = false;  // end of input: the monitor goes on without labels
        break;
      }
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] != '\n') {
          typed.push_back(buf[i]);
          continue;
        }
        const std::string reply = labeller->on_line(typed, state.latest_t_ns);
        typed.clear();
        if (reply.empty()) continue;
        // On a terminal the next redraw would wipe a printed line: the view keeps it instead.
        state.label_reply = reply;
        if (!tty) {
          std::printf("%s\n", reply.c_str());
          std::fflush(stdout);
        }
      }
    }
    if (Clock::now() >= next_refresh) {
      next_refresh += refresh;
      if (tty) {
        const std::string view = poise::render_monitor_view(state, sub, elapsed());
        std::fputs("\x1b[H\x1b[2J", stdout);
        std::fputs(view.c_str(), stdout);
      } else {
        std::printf("t=%.1f s cycle %llu wake %.1f us compute %.1f us overruns %llu drops %llu",
                    elapsed(), static_cast<unsigned long long>(state.timing.cycle),
                    static_cast<double>(state.timing.wake_latency_ns) / 1e3,
                    static_cast<double>(state.timing.compute_ns) / 1e3,
                    static_cast<unsigned long long>(state.timing.overruns),
                    static_cast<unsigned long long>(state.timing.ring_drops));
        if (state.have_estimates) {
          std::printf(" sagittal %.3f N m coronal %.3f N m", state.estimates.sagittal_Nm,
                      state.estimates.coronal_Nm);
        }
        std::printf("\n");
      }
      std::fflush(stdout);
    }
  }
  // A last take, so that what arrived while we were drawing is counted.
  sub.poll(std::chrono::milliseconds(0));
  const double t = elapsed();
  if (csv) csv->flush();

  std::printf("\npoise-monitor summary after %.1f s\n", t);
  std::fputs(poise::render_monitor_summary(sub, state.status, t).c_str(), stdout);
  if (const auto& st = state.status) {
    std::printf(
        "publisher: %llu per-cycle samples published, ring drops %llu, event drops %llu%s\n",
        static_cast<unsigned long long>(st->samples_published),
        static_cast<unsigned long long>(st->ring_drops),
        static_cast<unsigned long long>(st->event_drops),
        st->final_status ? " (final)" : " (last status seen)");
  }
  if (labeller) {
    std::printf("labels: %zu added, %zu in %s\n", labeller->added(), labeller->labels().size(),
                labeller->path().c_str());
  }
  if (csv) {
    std::printf("csv: %llu rows written to %s\n",
                static_cast<unsigned long long>(csv->rows_written()), o.csv_file.c_str());
  }
  return poise::kExitOk;
}

int run_cli(int argc, char** argv) {
  const poise::MonitorOptions o = poise::parse_monitor_options(argc, argv);
  if (o.help) {
    std::cout << poise::kMonitorUsage;
    return poise::kExitOk;
  }
  return run(o);
}

}  // namespace

int main(int argc, char** argv) {
  return poise::run_program("poise-monitor", run_cli, argc, argv);
}
