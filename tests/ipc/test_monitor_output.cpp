// poise-monitor's output without a network: the CSV join of per-cycle topics and the live
// view's labels.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_samples.hpp"
#include "tests/ipc/telemetry_test_support.hpp"
#include "ipc/telemetry/telemetry_names.hpp"
#include "tools/monitor/cycle_csv_writer.hpp"
#include "tools/monitor/demo_record.hpp"
#include "tools/monitor/monitor_state.hpp"
#include "tools/monitor/monitor_view.hpp"

namespace poise {
namespace {

std::vector<std::vector<std::string>> read_csv(const std::string& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      f.push_back(
          line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    rows.push_back(f);
  }
  return rows;
}

TEST(CycleCsvWriter, joins_topics_on_the_cycle_and_leaves_missing_ones_empty) {
  const std::string file = ::testing::TempDir() + "/cycle_csv_" + std::to_string(getpid());
  {
    CycleCsvWriter w(file, {TopicId::kState, TopicId::kTiming});
    TelemetryRecord r;
    poise_telemetry_State st{};
    poise_telemetry_Timing ti{};
    // Cycle 1's timing arrives before cycle 0's state; cycle 2 has no state (lost).
    for (uint64_t c : {1u, 0u, 2u}) {
      demo::make_demo_record(c, static_cast<int64_t>(c) * 10, r);
      fill_sample(r, static_cast<uint32_t>(c), 0, 0, ti);
      w.add(ti);
    }
    for (uint64_t c : {0u, 1u}) {
      demo::make_demo_record(c, static_cast<int64_t>(c) * 10, r);
      fill_sample(r, static_cast<uint32_t>(c), st);
      w.add(st);
    }
    w.write_ready();  // nothing is old enough yet
    EXPECT_EQ(w.rows_written(), 0u);
  }  // the destructor flushes
  const auto rows = read_csv(file);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][0], "cycle");
  EXPECT_EQ(rows[0][2], "policy_state");
  EXPECT_EQ(rows[0][4], "policy_reason");
  EXPECT_EQ(rows[0][6], "direction");
  EXPECT_EQ(rows[0][9], "push_height");
  EXPECT_EQ(rows[0][12], "wake_latency_ns");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), rows[0].size());
    EXPECT_EQ(rows[i][0], std::to_string(i - 1));
  }
  TelemetryRecord r1;
  demo::make_demo_record(1, 10, r1);
  // Codes as the estimator and the policy name them (demo cycle 1: state 0, region 1,
  // sagittal_dir 0, coronal_dir −1, magnitude 1, push height 1).
  EXPECT_EQ(rows[2][2], "standing");
  EXPECT_EQ(rows[2][5], "R1");
  EXPECT_EQ(rows[2][6], "falling_right");
  EXPECT_EQ(rows[2][7], "soft");
  EXPECT_EQ(rows[2][9], "high");
  EXPECT_EQ(rows[1][4], "push_detected");  // demo cycle 0 is a transition, reason 1
  EXPECT_EQ(rows[2][4], "none");
  EXPECT_EQ(rows[2][12], std::to_string(r1.wake_latency_ns));
  EXPECT_EQ(rows[3][2], "");  // cycle 2: state lost
  EXPECT_NE(rows[3][12], "");
  std::remove(file.c_str());
}

TEST(CycleCsvWriter, writes_rows_once_they_are_older_than_the_join_window) {
  const std::string file = ::testing::TempDir() + "/cycle_csv_w_" + std::to_string(getpid());
  CycleCsvWriter w(file, {TopicId::kTiming});
  poise_telemetry_Timing ti{};
  for (uint64_t c = 0; c <= CycleCsvWriter::kJoinWindow + 10; ++c) {
    ti.cycle = c;
    w.add(ti);
  }
  w.write_ready();
  EXPECT_EQ(w.rows_written(), 10u);
  ti.cycle = 3;  // later than its row: dropped, never written out of order
  w.add(ti);
  w.flush();
  EXPECT_EQ(w.rows_written(), CycleCsvWriter::kJoinWindow + 11);
  std::remove(file.c_str());
}

// The live view reads its loss figures from a subscriber; one on the test's loopback domain.
SubscriberConfig view_subscriber(TopicId topic) {
  test::use_loopback();
  SubscriberConfig sc;
  sc.domain_id = test::test_domain();
  sc.topics = {topic};
  return sc;
}

TEST(MonitorView, keeps_the_live_labellers_last_answer_on_the_redrawn_view) {
  TelemetrySubscriber sub(view_subscriber(TopicId::kCurrents));
  MonitorState s;
  EXPECT_EQ(render_monitor_view(s, sub, 1.0).find("labels "), std::string::npos);
  s.label_reply = "label 2: R9 from left, no magnitude at loop time 8130.112 s -> l.yaml";
  EXPECT_NE(render_monitor_view(s, sub, 1.0).find("labels " + s.label_reply + "\n"),
            std::string::npos);
}

TEST(MonitorView, labels_joints_channels_and_states_with_the_status_names) {
  TelemetrySubscriber sub(view_subscriber(TopicId::kCurrents));
  MonitorState s;
  TelemetryRecord r;
  demo::make_demo_record(1500, 0, r);
  fill_sample(r, 0, s.currents);
  fill_sample(r, 0, s.estimates);
  fill_sample(r, 0, s.commands);
  fill_sample(r, 0, s.state);
  s.have_currents = s.have_estimates = s.have_commands = s.have_state = true;
  s.status.emplace();
  s.status->message = "running without real-time privileges";
  s.status->joint_labels = {"LAR", "LAL"};
  s.status->channel_names = {"waist"};
  const std::string v = render_monitor_view(s, sub, 1.0);
  EXPECT_NE(v.find("NOT REAL-TIME"), std::string::npos);
  EXPECT_NE(v.find("running without real-time privileges"), std::string::npos);
  EXPECT_NE(v.find("LAL"), std::string::npos);
  EXPECT_NE(v.find("joint2"), std::string::npos);  // no name given: the index
  EXPECT_NE(v.find("waist"), std::string::npos);
  // Demo cycle 1500: countering, region R4, sagittal −1, coronal +1, class none.
  EXPECT_NE(v.find("state  countering"), std::string::npos) << v;
  EXPECT_NE(v.find("R4 falling_backward+falling_left none"), std::string::npos) << v;
  EXPECT_NE(v.find("currents"), std::string::npos);
  EXPECT_EQ(v.find("link "), std::string::npos);  // no wire, no link line
}

TEST(MonitorView, safe_mode_reasons_and_the_link_read_as_words) {
  TelemetrySubscriber sub(view_subscriber(TopicId::kState));
  MonitorState s;
  s.have_state = true;
  s.state.safe_mode_reasons = (1u << 0) | (1u << 3) | (1u << 9);
  s.status.emplace();
  // A table as poised publishes it (rt::safe_reason_bit_names), bit 0 first.
  s.status->safe_reason_names = {"estimate_unsafe", "policy_non_finite", "overruns", "fallen"};
  s.status->link_health = "current_board up rejecting; imu fresh; ssc32 up";
  s.status->link_counter_names = {"current_board.frames", "current_board.crc_errors",
                                  "ssc32.reply_timeouts"};
  s.status->link_counter_values = {1200, 3, 0};
  const std::string v = render_monitor_view(s, sub, 1.0);
  EXPECT_NE(v.find("safe mode ON (estimate_unsafe, fallen, bit9)"), std::string::npos) << v;
  EXPECT_NE(v.find("link   current_board up rejecting; imu fresh; ssc32 up"), std::string::npos)
      << v;
  EXPECT_NE(v.find("current_board.frames 1200 current_board.crc_errors 3"), std::string::npos)
      << v;
  EXPECT_EQ(v.find("reply_timeouts"), std::string::npos) << v;  // a counter still at 0

  TelemetryEvent e;
  e.kind = TelemetryEventKind::kSafeModeEntered;
  e.flags = 1u << 3;
  EXPECT_NE(describe_event(e, s.status->safe_reason_names).find("(fallen)"), std::string::npos)
      << describe_event(e, s.status->safe_reason_names);
  EXPECT_NE(describe_event(e).find("(bit3)"), std::string::npos) << describe_event(e);
}

TEST(MonitorView, events_read_in_the_estimator_s_and_the_policy_s_words) {
  TelemetryEvent t;
  t.cycle = 12;
  t.kind = TelemetryEventKind::kPolicyTransition;
  t.from_state = static_cast<int32_t>(BalanceState::kStanding);
  t.to_state = static_cast<int32_t>(BalanceState::kCountering);
  t.reason = static_cast<uint8_t>(TransitionReason::kPushDetected);
  EXPECT_NE(describe_event(t).find("standing -> countering (push_detected)"), std::string::npos)
      << describe_event(t);
  TelemetryEvent c;
  c.kind = TelemetryEventKind::kClassification;
  c.region = 3;
  c.sagittal_dir = -1;
  c.coronal_dir = 1;
  c.magnitude = static_cast<uint8_t>(MagnitudeClass::kMedium);
  c.magnitude_Nm = 2.5;
  EXPECT_NE(describe_event(c).find("R3 falling_backward+falling_left medium 2.50 N m"),
            std::string::npos)
      << describe_event(c);
}

}  // namespace
}  // namespace poise
