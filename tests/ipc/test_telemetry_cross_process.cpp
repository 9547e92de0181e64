// A producer in another process (poise-telemetry-demo, the fake 1 kHz loop) and subscribers
// here, over UDP on loopback: what arrives is intact, reliable events all arrive, a
// subscriber that joins late still gets the events, and poise-monitor records and summarises.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_subscriber.hpp"
#include "tests/ipc/child_process.hpp"
#include "tests/ipc/telemetry_test_support.hpp"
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

TEST(PoiseMonitor, exits_2_with_a_message_on_bad_flags) {
  const std::vector<std::vector<std::string>> bad = {
      {POISE_MONITOR_BIN, "--bogus"},          {POISE_MONITOR_BIN, "--duration", "abc"},
      {POISE_MONITOR_BIN, "--duration", "-1"}, {POISE_MONITOR_BIN, "--topics", "nosuch"},
      {POISE_MONITOR_BIN, "--topics"},         {POISE_MONITOR_BIN, "--csv"},
      {POISE_MONITOR_BIN, "--domain", "999"},
  };
  for (const auto& argv : bad) {
    test::ChildProcess p(argv, "/dev/null");
    ASSERT_TRUE(p.wait(seconds(10))) << argv[1];
    EXPECT_EQ(p.exit_code(), 2) << argv[1];
  }
}

}  // namespace
}  // namespace poise
