// A producer in another process (poise-telemetry-demo, the fake 1 kHz loop) and subscribers
// here, over UDP on loopback: what arrives is intact, reliable events all arrive, a
// subscriber that joins late still gets the events, and poise-monitor records and summarises.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_subscriber.hpp"
#include "tests/ipc/child_process.hpp"
#include "tests/ipc/telemetry_test_support.hpp"
#include "tools/labels/push_labels.hpp"
#include "tools/monitor/demo_record.hpp"

namespace poise {
namespace {

using std::chrono::seconds;

using test::sub_config;

std::vector<std::string> demo_args(const std::string& cycles, const std::string& events_every,
                                   const std::string& linger_s) {
  return {POISE_DEMO_BIN,
          "--domain",
          std::to_string(test::test_domain()),
          "--dds-config",
          test::kLoopbackXml,
          "--cycles",
          cycles,
          "--events-every",
          events_every,
          "--wait-subscriber",
          "15",
          "--linger",
          linger_s};
}

TEST(TelemetryCrossProcess, samples_from_another_process_arrive_intact) {
  TelemetrySubscriber sub(sub_config());
  uint64_t bad = 0, currents = 0, estimates = 0, commands = 0;
  std::vector<poise_telemetry_Event> events;
  bool final_seen = false;
  uint64_t published = 0, published_currents = 0;
  SubscriberHandlers h;
  h.currents = [&](const poise_telemetry_Currents& s) {
    TelemetryRecord r;
    demo::make_demo_record(s.cycle, s.t_ns, r);
    ++currents;
    bool ok = s.n_channels == r.n_channels && s.board_seq == r.current_seq;
    for (int i = 0; i < kMaxCurrentChannels; ++i) {
      ok = ok && s.counts[i] == r.counts[i] && s.i_A[i] == r.i_A[i];
    }
    bad += ok ? 0 : 1;
  };
  h.commands = [&](const poise_telemetry_Commands& s) {
    TelemetryRecord r;
    demo::make_demo_record(s.cycle, s.t_ns, r);
    ++commands;
    bool ok = s.n_joints == r.n_joints;
    for (int j = 0; j < kMaxJoints; ++j) ok = ok && s.q_cmd_rad[j] == r.q_cmd_rad[j];
    bad += ok ? 0 : 1;
  };
  h.estimates = [&](const poise_telemetry_Estimates& s) {
    TelemetryRecord r;
    demo::make_demo_record(s.cycle, s.t_ns, r);
    ++estimates;
    bool ok = s.flags == r.estimate_flags && s.sagittal_Nm == r.sagittal_Nm &&
              s.coronal_Nm == r.coronal_Nm && s.sagittal_rate_Nmps == r.sagittal_rate_Nmps;
    for (int j = 0; j < kMaxJoints; ++j) ok = ok && s.tau_ext_Nm[j] == r.tau_ext_Nm[j];
    bad += ok ? 0 : 1;
  };
  h.event = [&](const poise_telemetry_Event& e) { events.push_back(e); };
  h.status = [&](const poise_telemetry_Status& s) {
    if (s.final_status) {
      final_seen = true;
      published = s.samples_published;
      published_currents = s.topic_published[static_cast<std::size_t>(TopicId::kCurrents)];
    }
  };
  sub.set_handlers(h);

  test::ChildProcess demo_proc(demo_args("2000", "500", "0"), "/dev/null");
  ASSERT_TRUE(demo_proc.started());
  ASSERT_TRUE(test::poll_until(
      sub, [&] { return final_seen; }, seconds(25)));
  ASSERT_TRUE(demo_proc.wait(seconds(10)));
  EXPECT_EQ(demo_proc.exit_code(), 0);
  sub.poll(std::chrono::milliseconds(0));

  // Best effort may lose a sample on a busy machine; what does arrive must be exact.
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(currents, 0u);
  EXPECT_GT(commands, 0u);
  EXPECT_GT(estimates, 0u);
  EXPECT_LE(sub.stats(TopicId::kCurrents).received + sub.stats(TopicId::kCurrents).gaps, 2000u);
  EXPECT_EQ(published, 6u * 2000u);
  EXPECT_EQ(published_currents, 2000u);
  // Reliable: every event, in order.
  ASSERT_EQ(events.size(), 4u);
  for (std::size_t i = 0; i < events.size(); ++i) {
    TelemetryEvent expected;
    demo::make_demo_event(500 * i, events[i].t_ns, expected);
    EXPECT_EQ(events[i].cycle, 500 * i);
    EXPECT_EQ(events[i].from_state, expected.from_state);
    EXPECT_EQ(events[i].to_state, expected.to_state);
    EXPECT_EQ(events[i].magnitude_Nm, expected.magnitude_Nm);
    EXPECT_STREQ(events[i].text, expected.text);
  }
}

TEST(TelemetryCrossProcess, late_joiner_sees_the_events_published_before_it_started) {
  // The first subscriber only tells us when the producer has published all of its events.
  TelemetrySubscriber first(sub_config({TopicId::kEvents}));
  uint64_t first_last_cycle = 0;
  std::size_t first_count = 0;
  SubscriberHandlers h1;
  h1.event = [&](const poise_telemetry_Event& e) {
    ++first_count;
    first_last_cycle = e.cycle;
  };
  first.set_handlers(h1);
  std::vector<std::string> args = demo_args("600", "250", "30");
  args.insert(args.end(), {"--wait-topics", "events"});
  test::ChildProcess demo_proc(args, "/dev/null");
  ASSERT_TRUE(demo_proc.started());
  ASSERT_TRUE(test::poll_until(
      first, [&] { return first_count == 3; }, seconds(25)));
  EXPECT_EQ(first_last_cycle, 500u);

  TelemetrySubscriber late(sub_config({TopicId::kEvents, TopicId::kStatus}));
  std::vector<uint64_t> cycles;
  std::string message;
  SubscriberHandlers h2;
  h2.event = [&](const poise_telemetry_Event& e) { cycles.push_back(e.cycle); };
  h2.status = [&](const poise_telemetry_Status& s) { message = s.message; };
  late.set_handlers(h2);
  ASSERT_TRUE(test::poll_until(
      late, [&] { return cycles.size() == 3 && !message.empty(); }, seconds(15)));
  EXPECT_EQ(cycles, (std::vector<uint64_t>{0, 250, 500}));
  EXPECT_NE(message.find("demo"), std::string::npos);
}

TEST(PoiseMonitor, records_csv_rows_that_match_what_was_published) {
  test::use_loopback();
  const std::string dir = ::testing::TempDir();
  const std::string csv = dir + "/poise_monitor_test_" + std::to_string(getpid()) + ".csv";
  const std::string out = dir + "/poise_monitor_test_" + std::to_string(getpid()) + ".txt";
  test::ChildProcess monitor(
      {POISE_MONITOR_BIN, "--domain", std::to_string(test::test_domain()), "--dds-config",
       test::kLoopbackXml, "--csv", csv, "--topics", "currents,estimates", "timing", "status",
       "--plain", "--until-publisher-stops", "--duration", "25"},
      out);
  ASSERT_TRUE(monitor.started());
  std::vector<std::string> args = demo_args("1000", "0", "0");
  args.insert(args.end(), {"--wait-topics", "currents,estimates,timing,status"});
  test::ChildProcess demo_proc(args, "/dev/null");
  ASSERT_TRUE(demo_proc.wait(seconds(25)));
  EXPECT_EQ(demo_proc.exit_code(), 0);
  ASSERT_TRUE(monitor.wait(seconds(10)));
  EXPECT_EQ(monitor.exit_code(), 0);

  std::ifstream in(csv);
  std::string header;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_EQ(header.rfind("cycle,t_ns,board_seq,current_flags,n_channels,counts0,", 0), 0u);
  EXPECT_NE(header.find(",sagittal_Nm,"), std::string::npos);
  EXPECT_NE(header.find(",wake_latency_ns,"), std::string::npos);
  EXPECT_EQ(header.find("q_cmd"), std::string::npos);  // commands were not asked for
  std::string line;
  std::size_t rows = 0, checked = 0;
  uint64_t prev = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 6u);
    const uint64_t cycle = std::stoull(f[0]);
    if (rows > 0) {
      EXPECT_GT(cycle, prev);  // rows in cycle order
    }
    prev = cycle;
    ++rows;
    if (f[2].empty()) continue;  // currents lost for this cycle
    TelemetryRecord r;
    demo::make_demo_record(cycle, std::stoll(f[1]), r);
    EXPECT_EQ(std::stoul(f[2]), r.current_seq);
    EXPECT_EQ(std::stoul(f[4]), r.n_channels);
    for (int i = 0; i < kMaxCurrentChannels; ++i) {
      EXPECT_EQ(std::stoul(f[5 + static_cast<std::size_t>(i)]), r.counts[i]);
      EXPECT_EQ(std::stod(f[21 + static_cast<std::size_t>(i)]), r.i_A[i]);  // %.17g round-trips
    }
    ++checked;
  }
  EXPECT_GT(rows, 0u);
  EXPECT_GT(checked, 0u);
  EXPECT_LE(rows, 1000u);

  std::ifstream summary(out);
  const std::string text((std::istreambuf_iterator<char>(summary)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("poise-monitor summary"), std::string::npos);
  EXPECT_NE(text.find("currents"), std::string::npos);
  EXPECT_NE(text.find("(final)"), std::string::npos);
  EXPECT_NE(text.find("received %"), std::string::npos);
  std::remove(csv.c_str());
  std::remove(out.c_str());
}

// --labels: lines typed on the monitor's stdin while a publisher runs become labels in the
// file poise-train reads, each stamped with the loop time of a sample the monitor received.
TEST(PoiseMonitor, typed_labels_are_stamped_with_the_loop_time_of_a_received_sample) {
  test::use_loopback();
  const std::string dir = ::testing::TempDir();
  const std::string stem = dir + "/poise_monitor_labels_" + std::to_string(getpid());
  const std::string csv = stem + ".csv", out = stem + ".txt", labels = stem + ".yaml";
  std::remove(labels.c_str());
  test::ChildProcess monitor(
      {POISE_MONITOR_BIN, "--domain", std::to_string(test::test_domain()), "--dds-config",
       test::kLoopbackXml, "--csv", csv, "--topics", "timing,status", "--plain",
       "--until-publisher-stops", "--duration", "40", "--labels", labels, "--recording",
       "/tmp/pushes_7.rec"},
      out, /*pipe_stdin=*/true);
  ASSERT_TRUE(monitor.started());
  std::vector<std::string> args = demo_args("6000", "0", "0");
  args.insert(args.end(), {"--wait-topics", "timing,status"});
  test::ChildProcess demo_proc(args, "/dev/null");
  // Samples are arriving once a periodic line reports a cycle past 0.
  const auto samples_arriving = [&] {
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);) {
      const auto k = line.find(" cycle ");
      if (line.rfind("t=", 0) == 0 && k != std::string::npos && std::stoull(line.substr(k + 7)) > 0)
        return true;
    }
    return false;
  };
  const auto deadline = std::chrono::steady_clock::now() + seconds(25);
  while (!samples_arriving() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(samples_arriving());
  ASSERT_TRUE(monitor.write_stdin("R1 front 5\n"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(monitor.write_stdin("R77 front\nR9 left\n"));  // a bad line, then a good one
  ASSERT_TRUE(demo_proc.wait(seconds(30)));
  ASSERT_TRUE(monitor.wait(seconds(15)));
  EXPECT_EQ(monitor.exit_code(), 0);

  const std::vector<labels::PushLabel> got = labels::load_push_labels(labels);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].recording, "pushes_7.rec");
  EXPECT_EQ(got[0].region, 1);
  EXPECT_EQ(got[0].magnitude_Nm, 5.0);
  EXPECT_EQ(got[1].region, 9);
  EXPECT_EQ(got[1].from_deg, 90.0);
  ASSERT_TRUE(got[0].loop_time_s && got[1].loop_time_s);
  EXPECT_GT(*got[1].loop_time_s, *got[0].loop_time_s);
  // Each stamp is the loop time of a sample the monitor received (its CSV's t_ns column).
  std::set<int64_t> t_ns;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto a = line.find(',');
    t_ns.insert(std::stoll(line.substr(a + 1, line.find(',', a + 1) - a - 1)));
  }
  for (const labels::PushLabel& l : got) {
    const auto ns = static_cast<int64_t>(std::llround(*l.loop_time_s * 1e9));
    const auto it = t_ns.lower_bound(ns - 1000);
    EXPECT_TRUE(it != t_ns.end() && *it <= ns + 1000) << *l.loop_time_s;
  }
  std::ifstream o(out);
  const std::string text((std::istreambuf_iterator<char>(o)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("label not written: region 'R77'"), std::string::npos) << text;
  EXPECT_NE(text.find("labels: 2 added, 2 in "), std::string::npos) << text;
  for (const std::string& f : {csv, out, labels}) std::remove(f.c_str());
}

TEST(PoiseMonitor, exits_2_with_a_message_on_bad_flags) {
  const std::vector<std::vector<std::string>> bad = {
      {POISE_MONITOR_BIN, "--bogus"},          {POISE_MONITOR_BIN, "--duration", "abc"},
      {POISE_MONITOR_BIN, "--duration", "-1"}, {POISE_MONITOR_BIN, "--topics", "nosuch"},
      {POISE_MONITOR_BIN, "--topics"},         {POISE_MONITOR_BIN, "--csv"},
      {POISE_MONITOR_BIN, "--domain", "999"},
      {POISE_MONITOR_BIN, "--labels", "x.yaml"},  // without the recording it labels
      {POISE_MONITOR_BIN, "--recording", "x.rec"},
  };
  for (const auto& argv : bad) {
    test::ChildProcess p(argv, "/dev/null");
    ASSERT_TRUE(p.wait(seconds(10))) << argv[1];
    EXPECT_EQ(p.exit_code(), 2) << argv[1];
  }
}

}  // namespace
}  // namespace poise
