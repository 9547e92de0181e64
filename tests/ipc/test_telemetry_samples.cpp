// Record -> sample conversion, and the RT side of telemetry: filling a record and pushing it
// (and an event) into the rings allocates nothing.

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "ipc/telemetry/telemetry_samples.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/spsc_ring.hpp"
#include "tools/monitor/demo_record.hpp"

namespace poise {
namespace {

TEST(TelemetrySamples, rt_side_fill_and_push_allocates_nothing) {
  ASSERT_TRUE(rt::alloc_counting_active());
  rt::SpscRing<TelemetryRecord> records(64);
  rt::SpscRing<TelemetryEvent> events(8);
  TelemetryRecord r;
  TelemetryEvent e;
  rt::AllocScope scope;
  for (uint64_t c = 0; c < 200; ++c) {  // overflows both rings: the drop path too
    demo::make_demo_record(c, 0, r);
    (void)records.try_push(r);
    e.set_text("classified R1");
    (void)events.try_push(e);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(records.dropped(), 200u - 64u);
}

TEST(TelemetrySamples, conversion_copies_every_field_and_allocates_nothing) {
  TelemetryRecord r;
  demo::make_demo_record(12345, 987654321, r);
  r.overruns = 3;
  r.safe_mode_reasons = 0x5;
  poise_telemetry_Currents cu{};
  poise_telemetry_Estimates es{};
  poise_telemetry_Timing ti{};
  poise_telemetry_State st{};
  rt::AllocScope scope;
  fill_sample(r, 42, cu);
  fill_sample(r, 43, es);
  fill_sample(r, 44, 7, 8, ti);
  fill_sample(r, 45, st);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(cu.cycle, 12345u);
  EXPECT_EQ(cu.seq, 42u);
  EXPECT_EQ(cu.t_ns, 987654321);
  EXPECT_EQ(cu.counts[10], r.counts[10]);
  EXPECT_EQ(cu.i_A[3], r.i_A[3]);
  EXPECT_EQ(es.seq, 43u);
  EXPECT_EQ(es.tau_ext_Nm[22], r.tau_ext_Nm[22]);
  EXPECT_EQ(es.coronal_rate_Nmps, r.coronal_rate_Nmps);
  EXPECT_EQ(ti.overruns, 3u);
  EXPECT_EQ(ti.ring_drops, 7u);
  EXPECT_EQ(ti.event_drops, 8u);
  EXPECT_EQ(st.safe_mode_reasons, 0x5u);
}

TEST(TelemetrySamples, event_text_is_truncated_and_always_terminated) {
  TelemetryEvent e;
  e.set_text("this text is considerably longer than forty-seven characters in total");
  EXPECT_EQ(std::strlen(e.text), TelemetryEvent::kTextSize - 1);
  std::memset(e.text, 'x', sizeof(e.text));  // unterminated, as if set_text were bypassed
  poise_telemetry_Event s{};
  fill_sample(e, 0, s);
  EXPECT_EQ(std::strlen(s.text), sizeof(s.text) - 1);
  e.set_text(nullptr);
  EXPECT_STREQ(e.text, "");
}

TEST(TelemetrySamples, event_and_status_samples_read_back_into_what_was_published) {
  TelemetryEvent e;
  e.cycle = 77;
  e.t_ns = 123456789;
  e.kind = TelemetryEventKind::kClassification;
  e.region = 4;
  e.sagittal_dir = -1;
  e.coronal_dir = 1;
  e.magnitude = 2;
  e.reason = 5;
  e.magnitude_Nm = 1.25;
  e.from_state = 1;
  e.to_state = 3;
  e.flags = 0x9;
  e.set_text("classified R4");
  poise_telemetry_Event s{};
  fill_sample(e, 5, s);
  TelemetryEvent back;
  rt::AllocScope scope;
  read_sample(s, back);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(back.cycle, e.cycle);
  EXPECT_EQ(back.t_ns, e.t_ns);
  EXPECT_EQ(back.kind, e.kind);
  EXPECT_EQ(back.region, e.region);
  EXPECT_EQ(back.sagittal_dir, e.sagittal_dir);
  EXPECT_EQ(back.coronal_dir, e.coronal_dir);
  EXPECT_EQ(back.magnitude, e.magnitude);
  EXPECT_EQ(back.reason, e.reason);
  EXPECT_EQ(back.magnitude_Nm, e.magnitude_Nm);
  EXPECT_EQ(back.from_state, e.from_state);
  EXPECT_EQ(back.to_state, e.to_state);
  EXPECT_EQ(back.flags, e.flags);
  EXPECT_STREQ(back.text, "classified R4");

  char policy[] = "SCHED_FIFO", message[] = "ok", j0[] = "LAL", j1[] = "LAR", st0[] = "standing";
  char* joints[] = {j0, j1};
  char* states[] = {st0};
  poise_telemetry_Status ss{};
  ss.t_ns = 42;
  ss.status_seq = 7;
  ss.realtime = true;
  ss.sched_policy = policy;
  ss.priority = 80;
  ss.cpu = 2;
  ss.mlocked = true;
  ss.rate_hz = 1000.0;
  ss.message = message;
  ss.joint_names._length = 2;
  ss.joint_names._buffer = joints;
  ss.policy_state_names._length = 1;
  ss.policy_state_names._buffer = states;
  char health[] = "current_board up rejecting", crc[] = "current_board.crc_errors";
  char* link_names[] = {crc};
  uint64_t link_values[] = {29};
  ss.link_health = health;
  ss.link_counter_names._length = 1;
  ss.link_counter_names._buffer = link_names;
  ss.link_counter_values._length = 1;
  ss.link_counter_values._buffer = link_values;
  ss.records_popped = 11;
  ss.ring_drops = 3;
  ss.event_drops = 1;
  ss.samples_published = 66;
  ss.topic_published[static_cast<std::size_t>(TopicId::kImu)] = 9;
  ss.final_status = true;
  ReceivedStatus r;
  read_sample(ss, r);
  EXPECT_TRUE(r.realtime);
  EXPECT_EQ(r.sched_policy, "SCHED_FIFO");
  EXPECT_EQ(r.priority, 80);
  EXPECT_EQ(r.cpu, 2);
  EXPECT_TRUE(r.mlocked);
  EXPECT_EQ(r.rate_hz, 1000.0);
  EXPECT_EQ(r.message, "ok");
  EXPECT_EQ(r.joint_names, (std::vector<std::string>{"LAL", "LAR"}));
  EXPECT_TRUE(r.channel_names.empty());
  EXPECT_EQ(r.policy_state_names, (std::vector<std::string>{"standing"}));
  EXPECT_EQ(r.link_health, "current_board up rejecting");
  EXPECT_EQ(r.link_counter_names, (std::vector<std::string>{"current_board.crc_errors"}));
  EXPECT_EQ(r.link_counter_values, (std::vector<uint64_t>{29}));
  EXPECT_EQ(r.t_ns, 42);
  EXPECT_EQ(r.status_seq, 7u);
  EXPECT_EQ(r.records_popped, 11u);
  EXPECT_EQ(r.ring_drops, 3u);
  EXPECT_EQ(r.event_drops, 1u);
  EXPECT_EQ(r.samples_published, 66u);
  EXPECT_EQ(r.topic_published[static_cast<std::size_t>(TopicId::kImu)], 9u);
  EXPECT_TRUE(r.final_status);
}

}  // namespace
}  // namespace poise
