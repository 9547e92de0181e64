// The publisher and the subscriber library in one process, over the loopback configuration:
// content, QoS (transient-local events and status), drop counting, decimation, shutdown and
// the ROS 2-compatible topics.

#include <dirent.h>
#include <gtest/gtest.h>
#include <sched.h>

#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "ipc/telemetry/telemetry_publisher.hpp"
#include "ipc/telemetry/telemetry_samples.hpp"
#include "ipc/telemetry/telemetry_subscriber.hpp"
#include "tests/ipc/telemetry_test_support.hpp"
#include "tools/monitor/demo_record.hpp"

namespace poise {
namespace {

using std::chrono::seconds;

TelemetryConfig pub_config() {
  test::use_loopback();
  TelemetryConfig c;
  c.domain_id = test::test_domain();
  c.status_period_ms = 100;
  return c;
}

using test::sub_config;

// The demo's joints and channels, named as poised names them (URDF names and labels).
TelemetryNames demo_names() {
  TelemetryNames n;
  for (int j = 0; j < demo::kDemoJoints; ++j) {
    n.joint_names.push_back(std::string("joint_").append(std::to_string(j)).append("_urdf"));
    n.joint_labels.push_back(std::string("J").append(std::to_string(j)));
  }
  for (int c = 0; c < demo::kDemoChannels; ++c) {
    n.channel_names.push_back(std::string("ch").append(std::to_string(c)));
  }
  n.safe_reason_names = {"estimate_unsafe", "fallen"};
  return n;
}

TelemetryRecord demo(uint64_t cycle) {
  TelemetryRecord r;
  demo::make_demo_record(cycle, static_cast<int64_t>(cycle) * 1000000 + 5, r);
  return r;
}

struct Rings {
  rt::SpscRing<TelemetryRecord> records{1024};
  rt::SpscRing<TelemetryEvent> events{64};
};

TEST(TelemetryPublisher, per_cycle_samples_arrive_intact) {
  TelemetrySubscriber sub(sub_config());
  std::map<uint64_t, poise_telemetry_Currents> currents;
  std::map<uint64_t, poise_telemetry_Commands> commands;
  std::map<uint64_t, poise_telemetry_Imu> imu;
  std::map<uint64_t, poise_telemetry_Estimates> estimates;
  std::map<uint64_t, poise_telemetry_State> state;
  std::map<uint64_t, poise_telemetry_Timing> timing;
  SubscriberHandlers h;
  h.currents = [&](const auto& s) { currents[s.cycle] = s; };
  h.commands = [&](const auto& s) { commands[s.cycle] = s; };
  h.imu = [&](const auto& s) { imu[s.cycle] = s; };
  h.estimates = [&](const auto& s) { estimates[s.cycle] = s; };
  h.state = [&](const auto& s) { state[s.cycle] = s; };
  h.timing = [&](const auto& s) { timing[s.cycle] = s; };
  sub.set_handlers(h);

  Rings rings;
  TelemetryPublisher pub(pub_config(), demo_names(), rings.records, rings.events);
  pub.start();
  ASSERT_TRUE(pub.wait_for_readers(seconds(10)));
  ASSERT_TRUE(sub.wait_for_writers(seconds(10)));

  constexpr uint64_t kN = 200;
  for (uint64_t c = 0; c < kN; ++c) ASSERT_TRUE(rings.records.try_push(demo(c)));
  ASSERT_TRUE(test::poll_until(sub, [&] { return timing.size() == kN; }));
  pub.stop();
  sub.poll(std::chrono::milliseconds(0));

  ASSERT_EQ(currents.size(), kN);
  ASSERT_EQ(commands.size(), kN);
  ASSERT_EQ(imu.size(), kN);
  ASSERT_EQ(estimates.size(), kN);
  ASSERT_EQ(state.size(), kN);
  for (uint64_t c = 0; c < kN; ++c) {
    const TelemetryRecord r = demo(c);
    const auto& cu = currents.at(c);
    EXPECT_EQ(cu.seq, c);
    EXPECT_EQ(cu.t_ns, r.t_ns);
    EXPECT_EQ(cu.board_seq, r.current_seq);
    EXPECT_EQ(cu.n_channels, r.n_channels);
    for (int i = 0; i < kMaxCurrentChannels; ++i) {
      EXPECT_EQ(cu.counts[i], r.counts[i]);
      EXPECT_EQ(cu.i_A[i], r.i_A[i]);
    }
    const auto& co = commands.at(c);
    EXPECT_EQ(co.n_joints, r.n_joints);
    for (int j = 0; j < kMaxJoints; ++j) EXPECT_EQ(co.q_cmd_rad[j], r.q_cmd_rad[j]);
    const auto& im = imu.at(c);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(im.gyro_radps[k], r.gyro_radps[k]);
      EXPECT_EQ(im.accel_mps2[k], r.accel_mps2[k]);
    }
    std::array<double, 4> q{};
    tilt_quaternion(r, q);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(im.q_WB_wxyz[k], q[k]);
    const auto& es = estimates.at(c);
    EXPECT_EQ(es.flags, r.estimate_flags);
    EXPECT_EQ(es.joint_valid_mask, r.joint_valid_mask);
    for (int j = 0; j < kMaxJoints; ++j) EXPECT_EQ(es.tau_ext_Nm[j], r.tau_ext_Nm[j]);
    EXPECT_EQ(es.sagittal_Nm, r.sagittal_Nm);
    EXPECT_EQ(es.sagittal_rate_Nmps, r.sagittal_rate_Nmps);
    EXPECT_EQ(es.coronal_Nm, r.coronal_Nm);
    EXPECT_EQ(es.coronal_rate_Nmps, r.coronal_rate_Nmps);
    EXPECT_EQ(es.estimator_flags, r.estimator_flags);
    EXPECT_EQ(es.saturated_mask, r.saturated_mask);
    EXPECT_EQ(es.sagittal_counts, r.sagittal_counts);
    EXPECT_EQ(es.coronal_counts, r.coronal_counts);
    EXPECT_EQ(es.sagittal_counts_dif, r.sagittal_counts_dif);
    EXPECT_EQ(es.coronal_counts_dif, r.coronal_counts_dif);
    EXPECT_EQ(es.tilt_pitch_rad, r.tilt_pitch_rad);
    EXPECT_EQ(es.tilt_roll_rad, r.tilt_roll_rad);
    EXPECT_EQ(es.pitch_rate_radps, r.pitch_rate_radps);
    EXPECT_EQ(es.roll_rate_radps, r.roll_rate_radps);
    EXPECT_EQ(es.accel_fwd_mps2, r.accel_fwd_mps2);
    EXPECT_EQ(es.accel_left_mps2, r.accel_left_mps2);
    EXPECT_EQ(es.load_share_left, r.load_share_left);
    EXPECT_EQ(es.push_Nm, r.push_Nm);
    const auto& st = state.at(c);
    EXPECT_EQ(st.policy_state, r.policy_state);
    EXPECT_EQ(st.policy_reason, r.policy_reason);
    EXPECT_EQ(st.policy_transition, r.policy_transition != 0);
    EXPECT_EQ(st.region, r.region);
    EXPECT_EQ(st.sagittal_dir, r.sagittal_dir);
    EXPECT_EQ(st.coronal_dir, r.coronal_dir);
    EXPECT_EQ(st.magnitude, r.magnitude);
    EXPECT_EQ(st.push_height, r.push_height);
    EXPECT_EQ(st.push_active, r.push_active != 0);
    EXPECT_EQ(st.pose_progress, r.pose_progress);
    const auto& ti = timing.at(c);
    EXPECT_EQ(ti.wake_latency_ns, r.wake_latency_ns);
    EXPECT_EQ(ti.compute_ns, r.compute_ns);
    EXPECT_EQ(ti.loop_period_ns, r.loop_period_ns);
    EXPECT_EQ(ti.overruns, r.overruns);
    EXPECT_EQ(ti.ring_drops, 0u);
  }
  EXPECT_EQ(sub.stats(TopicId::kCurrents).received, kN);
  EXPECT_EQ(sub.stats(TopicId::kCurrents).gaps, 0u);
  EXPECT_EQ(pub.stats().samples_published, 6 * kN);
  EXPECT_EQ(pub.stats().write_errors, 0u);
}

TEST(TelemetryPublisher, late_joining_subscriber_gets_latest_events_and_status) {
  TelemetryConfig cfg = pub_config();
  cfg.event_history = 4;
  Rings rings;
  TelemetryPublisher pub(cfg, demo_names(), rings.records, rings.events);
  TelemetryStatus status;
  status.message = "running without real-time privileges";
  pub.set_status(status);
  pub.start();
  for (uint64_t c = 0; c < 10; ++c) {
    TelemetryEvent e;
    demo::make_demo_event(c, static_cast<int64_t>(c), e);
    e.region = static_cast<int32_t>(100 + c);
    ASSERT_TRUE(rings.events.try_push(e));
  }
  // Written before any subscriber exists.
  const auto deadline = std::chrono::steady_clock::now() + seconds(10);
  while (pub.stats().events_published < 10 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(pub.stats().events_published, 10u);

  TelemetrySubscriber sub(sub_config({TopicId::kEvents, TopicId::kStatus}));
  std::vector<poise_telemetry_Event> events;
  std::string message;
  std::vector<std::string> names;
  SubscriberHandlers h;
  std::vector<TelemetryEvent> decoded;
  std::vector<std::string> decoded_names;
  h.event = [&](const poise_telemetry_Event& e) { events.push_back(e); };
  h.status = [&](const poise_telemetry_Status& s) {
    message = s.message;
    names.clear();
    for (uint32_t i = 0; i < s.policy_state_names._length; ++i) {
      names.emplace_back(s.policy_state_names._buffer[i]);
    }
  };
  h.decoded_event = [&](const TelemetryEvent& e) { decoded.push_back(e); };
  ReceivedStatus decoded_status;
  h.decoded_status = [&](const ReceivedStatus& s) {
    decoded_names = s.policy_state_names;
    decoded_status = s;
  };
  sub.set_handlers(h);
  const bool got = test::poll_until(sub, [&] { return events.size() >= 4 && !message.empty(); });
  ASSERT_TRUE(got) << events.size() << " events, first seq "
                   << (events.empty() ? -1 : static_cast<int>(events[0].seq))
                   << ", status message \"" << message << "\"";
  // Keep-last 4 on the writer: the late joiner gets exactly the last four, in order.
  ASSERT_EQ(events.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(events[i].seq, 6 + i);
    EXPECT_EQ(events[i].cycle, 6 + i);
    EXPECT_EQ(events[i].region, static_cast<int32_t>(106 + i));
    EXPECT_EQ(events[i].kind, static_cast<uint8_t>(TelemetryEventKind::kPolicyTransition));
    EXPECT_STREQ(events[i].text, "demo transition");
  }
  EXPECT_EQ(message, "running without real-time privileges");
  // The policy's own table, in BalanceState order.
  EXPECT_EQ(names, (std::vector<std::string>{"standing", "countering", "holding", "returning",
                                             "safe", "stepping", "landing"}));
  // The decoded handlers see the same samples as values.
  ASSERT_EQ(decoded.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(decoded[i].cycle, 6 + i);
    EXPECT_EQ(decoded[i].region, static_cast<int32_t>(106 + i));
    EXPECT_EQ(decoded[i].kind, TelemetryEventKind::kPolicyTransition);
    EXPECT_STREQ(decoded[i].text, "demo transition");
  }
  EXPECT_EQ(decoded_names, names);
  EXPECT_EQ(decoded_status.joint_names, demo_names().joint_names);
  EXPECT_EQ(decoded_status.joint_labels, demo_names().joint_labels);
  EXPECT_EQ(decoded_status.channel_names, demo_names().channel_names);
  ASSERT_EQ(decoded_status.region_names.size(), 11u);
  EXPECT_EQ(decoded_status.region_names[3], "R3");
  ASSERT_EQ(decoded_status.transition_reason_names.size(), 15u);  // with the steps' six
  EXPECT_EQ(decoded_status.transition_reason_names[1], "push_detected");
  EXPECT_EQ(decoded_status.transition_reason_names[9], "capture_outside");
  EXPECT_EQ(decoded_status.transition_reason_names[13], "hard_push");
  EXPECT_EQ(decoded_status.magnitude_names,
            (std::vector<std::string>{"none", "soft", "medium", "hard"}));
  EXPECT_EQ(decoded_status.push_height_names,
            (std::vector<std::string>{"unknown", "high", "low"}));
  EXPECT_EQ(decoded_status.safe_reason_names, demo_names().safe_reason_names);
}

TEST(TelemetryPublisher, full_ring_counts_drops_and_publishes_the_count) {
  TelemetrySubscriber sub(sub_config({TopicId::kTiming, TopicId::kStatus}));
  std::vector<poise_telemetry_Timing> timing;
  uint64_t final_ring_drops = 0;
  bool final_seen = false;
  SubscriberHandlers h;
  h.timing = [&](const poise_telemetry_Timing& t) { timing.push_back(t); };
  h.status = [&](const poise_telemetry_Status& s) {
    if (s.final_status) {
      final_seen = true;
      final_ring_drops = s.ring_drops;
    }
  };
  sub.set_handlers(h);

  rt::SpscRing<TelemetryRecord> records(8);
  rt::SpscRing<TelemetryEvent> events(4);
  TelemetryPublisher pub(pub_config(), demo_names(), records, events);
  ASSERT_TRUE(pub.wait_for_readers(seconds(10), {TopicId::kTiming, TopicId::kStatus}));
  ASSERT_TRUE(sub.wait_for_writers(seconds(10)));

  // The publisher is not draining yet: 8 fit, the other 12 are refused and counted.
  int accepted = 0;
  for (uint64_t c = 0; c < 20; ++c) accepted += records.try_push(demo(c)) ? 1 : 0;
  EXPECT_EQ(accepted, 8);
  EXPECT_EQ(records.dropped(), 12u);
  TelemetryEvent e;
  for (int i = 0; i < 6; ++i) (void)events.try_push(e);
  EXPECT_EQ(events.dropped(), 2u);

  pub.start();
  ASSERT_TRUE(test::poll_until(sub, [&] { return timing.size() == 8; }));
  pub.stop();
  ASSERT_TRUE(test::poll_until(sub, [&] { return final_seen; }));
  for (std::size_t i = 0; i < timing.size(); ++i) {
    EXPECT_EQ(timing[i].cycle, i);  // the oldest eight survive, in order
    EXPECT_EQ(timing[i].ring_drops, 12u);
    EXPECT_EQ(timing[i].event_drops, 2u);
  }
  EXPECT_EQ(final_ring_drops, 12u);
  EXPECT_EQ(pub.stats().records_popped, 8u);
}

TEST(TelemetryPublisher, stop_drains_the_rings_and_joins_the_thread) {
  TelemetrySubscriber sub(sub_config({TopicId::kCurrents, TopicId::kEvents, TopicId::kStatus}));
  bool final_seen = false;
  uint64_t final_popped = 0;
  SubscriberHandlers h;
  h.status = [&](const poise_telemetry_Status& s) {
    if (s.final_status) {
      final_seen = true;
      final_popped = s.records_popped;
    }
  };
  sub.set_handlers(h);

  Rings rings;
  {
    TelemetryPublisher never_started(pub_config(), demo_names(), rings.records, rings.events);
    never_started.stop();  // neither hangs nor throws
    EXPECT_FALSE(never_started.running());
  }
  TelemetryPublisher pub(pub_config(), demo_names(), rings.records, rings.events);
  pub.start();
  pub.start();  // a second start is a no-op
  EXPECT_TRUE(pub.running());
  ASSERT_TRUE(sub.wait_for_writers(seconds(10)));
  ASSERT_TRUE(pub.wait_for_readers(seconds(10), {TopicId::kCurrents, TopicId::kEvents}));
  for (uint64_t c = 0; c < 500; ++c) ASSERT_TRUE(rings.records.try_push(demo(c)));
  TelemetryEvent e;
  e.set_text("last words");
  ASSERT_TRUE(rings.events.try_push(e));
  pub.stop();
  EXPECT_FALSE(pub.running());
  EXPECT_EQ(rings.records.size_approx(), 0u);
  EXPECT_EQ(rings.events.size_approx(), 0u);
  EXPECT_EQ(pub.stats().records_popped, 500u);
  EXPECT_EQ(pub.stats().events_published, 1u);
  pub.stop();  // idempotent

  ASSERT_TRUE(test::poll_until(sub, [&] {
    return final_seen && sub.stats(TopicId::kCurrents).received == 500 &&
           sub.stats(TopicId::kEvents).received == 1;
  }));
  EXPECT_EQ(final_popped, 500u);

  // And it can run again.
  final_seen = false;
  pub.start();
  ASSERT_TRUE(rings.records.try_push(demo(500)));
  pub.stop();
  EXPECT_EQ(pub.stats().records_popped, 501u);
  ASSERT_TRUE(test::poll_until(sub, [&] { return final_seen; }));
  EXPECT_EQ(final_popped, 501u);
}

TEST(TelemetryPublisher, disabled_publisher_has_no_dds_entities_but_drains_the_rings) {
  TelemetryConfig cfg = pub_config();
  cfg.enabled = false;
  TelemetrySubscriber sub(sub_config({TopicId::kCurrents, TopicId::kStatus}));
  Rings rings;
  TelemetryPublisher pub(cfg, demo_names(), rings.records, rings.events);
  pub.set_status(TelemetryStatus{});
  pub.start();
  for (uint64_t c = 0; c < 100; ++c) ASSERT_TRUE(rings.records.try_push(demo(c)));
  ASSERT_TRUE(rings.events.try_push(TelemetryEvent{}));
  pub.stop();
  EXPECT_EQ(pub.stats().records_popped, 100u);
  EXPECT_EQ(rings.records.size_approx(), 0u);
  EXPECT_EQ(rings.events.size_approx(), 0u);
  EXPECT_EQ(pub.stats().samples_published, 0u);
  EXPECT_EQ(pub.stats().status_published, 0u);
  for (TopicId id : kAllTopics) EXPECT_EQ(pub.matched_readers(id), 0u);
  sub.poll(std::chrono::milliseconds(100));
  EXPECT_EQ(sub.matched_writers(TopicId::kCurrents), 0u);
  EXPECT_EQ(sub.stats(TopicId::kStatus).received, 0u);
}

// Each thread of this process as the kernel schedules it: name, policy and priority.
struct TaskSched {
  std::string name;
  int policy = -1;
  int priority = -1;
};
std::vector<TaskSched> process_threads() {
  std::vector<TaskSched> v;
  DIR* d = opendir("/proc/self/task");
  if (d == nullptr) return v;
  while (const dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    const pid_t tid = static_cast<pid_t>(std::stol(e->d_name));
    TaskSched t;
    std::ifstream(std::string("/proc/self/task/") + e->d_name + "/comm") >> t.name;
    t.policy = sched_getscheduler(tid);
    sched_param p{};
    if (sched_getparam(tid, &p) == 0) t.priority = p.sched_priority;
    v.push_back(t);
  }
  closedir(d);
  return v;
}

// The thread gets the priority asked for, as the kernel sees it; Cyclone's threads (made by
// the constructor) and the starting thread keep the normal scheduler. Without the privilege,
// the status says why and the thread stays on the normal scheduler.
TEST(TelemetryPublisher, thread_runs_at_the_fifo_priority_it_is_started_with_and_no_other_does) {
  Rings rings;
  TelemetryPublisher pub(pub_config(), demo_names(), rings.records, rings.events);
  constexpr int kPriority = 7;
  pub.start(kPriority);
  const rt::RtStatus st = pub.thread_status();
  const bool granted = st.policy == "SCHED_FIFO";
  if (granted) {
    EXPECT_EQ(st.priority, kPriority);
    EXPECT_FALSE(st.degraded);
  } else {
    EXPECT_TRUE(st.degraded);
    EXPECT_NE(st.message.find("SCHED_FIFO"), std::string::npos) << st.message;
  }
  int telemetry_threads = 0;
  const std::vector<TaskSched> threads = process_threads();
  for (const TaskSched& t : threads) {
    if (t.name == TelemetryPublisher::kThreadName) {
      ++telemetry_threads;
      EXPECT_EQ(t.policy, granted ? SCHED_FIFO : SCHED_OTHER);
      EXPECT_EQ(t.priority, granted ? kPriority : 0);
    } else {
      EXPECT_EQ(t.policy, SCHED_OTHER) << t.name;
    }
  }
  EXPECT_EQ(telemetry_threads, 1);
  EXPECT_GT(threads.size(), 2u) << "Cyclone's threads are not among the ones checked";
  // It still does its work there.
  for (uint64_t c = 0; c < 10; ++c) ASSERT_TRUE(rings.records.try_push(demo(c)));
  pub.stop();
  EXPECT_EQ(pub.stats().records_popped, 10u);

  // Started again with 0: the normal scheduler.
  pub.start(0);
  EXPECT_EQ(pub.thread_status().policy, "SCHED_OTHER");
  EXPECT_FALSE(pub.thread_status().degraded);
  for (const TaskSched& t : process_threads()) {
    if (t.name == TelemetryPublisher::kThreadName) {
      EXPECT_EQ(t.policy, SCHED_OTHER);
    }
  }
  pub.stop();
}

// On SCHED_FIFO a backlog goes out one batch per wake-up, with a sleep after each, so that
// the normal scheduler's threads on the CPU get it between batches; on the normal scheduler
// the thread drains the backlog without sleeping.
TEST(TelemetryPublisher, fifo_thread_sleeps_after_each_batch_of_a_backlog) {
  for (const int priority : {7, 0}) {
    TelemetryConfig cfg = pub_config();
    cfg.enabled = false;
    cfg.max_batch = 4;
    Rings rings;
    for (uint64_t c = 0; c < 40; ++c) ASSERT_TRUE(rings.records.try_push(demo(c)));
    TelemetryPublisher pub(cfg, demo_names(), rings.records, rings.events);
    pub.start(priority);
    const bool fifo = pub.thread_status().policy == "SCHED_FIFO";
    if (priority > 0 && !fifo) {
      GTEST_SKIP() << "no SCHED_FIFO here: " << pub.thread_status().message;
    }
    while (rings.records.size_approx() > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    pub.stop();
    EXPECT_EQ(pub.stats().records_popped, 40u);
    if (fifo) {
      EXPECT_GE(pub.stats().paced_sleeps, 10u) << "40 records, 4 a batch";
    } else {
      EXPECT_EQ(pub.stats().paced_sleeps, 0u);
    }
  }
}

TEST(TelemetryPublisher, decimation_publishes_every_nth_cycle_per_topic) {
  TelemetryConfig cfg = pub_config();
  cfg.decimation.imu = 5;
  cfg.decimation.state = 3;
  cfg.decimation.timing = 0;  // off: no writer at all
  TelemetrySubscriber sub(
      sub_config({TopicId::kCurrents, TopicId::kImu, TopicId::kState, TopicId::kTiming}));
  std::vector<uint64_t> imu_cycles, state_cycles, state_seqs;
  SubscriberHandlers h;
  h.imu = [&](const poise_telemetry_Imu& s) { imu_cycles.push_back(s.cycle); };
  h.state = [&](const poise_telemetry_State& s) {
    state_cycles.push_back(s.cycle);
    state_seqs.push_back(s.seq);
  };
  sub.set_handlers(h);

  Rings rings;
  TelemetryPublisher pub(cfg, demo_names(), rings.records, rings.events);
  pub.start();
  ASSERT_TRUE(
      pub.wait_for_readers(seconds(10), {TopicId::kCurrents, TopicId::kImu, TopicId::kState}));
  for (uint64_t c = 0; c < 100; ++c) ASSERT_TRUE(rings.records.try_push(demo(c)));
  ASSERT_TRUE(test::poll_until(sub, [&] {
    return sub.stats(TopicId::kCurrents).received == 100 && imu_cycles.size() == 20 &&
           state_cycles.size() == 34;
  }));
  pub.stop();
  sub.poll(std::chrono::milliseconds(0));
  for (std::size_t i = 0; i < imu_cycles.size(); ++i) EXPECT_EQ(imu_cycles[i], 5 * i);
  for (std::size_t i = 0; i < state_cycles.size(); ++i) {
    EXPECT_EQ(state_cycles[i], 3 * i);
    EXPECT_EQ(state_seqs[i], i);  // seq counts published samples: a decimated topic has no gaps
  }
  EXPECT_EQ(sub.stats(TopicId::kState).gaps, 0u);
  EXPECT_EQ(sub.stats(TopicId::kTiming).received, 0u);
  EXPECT_EQ(sub.matched_writers(TopicId::kTiming), 0u);
  EXPECT_EQ(pub.matched_readers(TopicId::kTiming), 0u);
  EXPECT_EQ(pub.stats().per_topic[static_cast<std::size_t>(TopicId::kImu)], 20u);
}

TEST(TelemetryPublisher, ros2_option_publishes_joint_states_imu_and_torque_with_ros_names) {
  TelemetryConfig cfg = pub_config();
  cfg.ros2.enabled = true;
  cfg.ros2.joint_states = 1;
  cfg.ros2.imu = 2;
  cfg.ros2.external_torque = 1;
  TelemetrySubscriber sub(
      sub_config({TopicId::kRosJointStates, TopicId::kRosImu, TopicId::kRosExternalTorque}));
  std::vector<std::vector<std::string>> names;
  std::vector<std::vector<double>> positions, efforts;
  std::vector<sensor_msgs_msg_dds__Imu_> imus;
  SubscriberHandlers h;
  auto seq = [](const dds_sequence_double& q) {
    return std::vector<double>(q._buffer, q._buffer + q._length);
  };
  h.ros_joint_states = [&](const sensor_msgs_msg_dds__JointState_& m) {
    std::vector<std::string> n;
    for (uint32_t i = 0; i < m.name._length; ++i) n.emplace_back(m.name._buffer[i]);
    names.push_back(n);
    positions.push_back(seq(m.position));
    EXPECT_GT(m.header.stamp.sec, 0);
  };
  h.ros_external_torque = [&](const sensor_msgs_msg_dds__JointState_& m) {
    efforts.push_back(seq(m.effort));
    EXPECT_EQ(m.position._length, 0u);
  };
  h.ros_imu = [&](const sensor_msgs_msg_dds__Imu_& m) {
    imus.push_back(m);
    EXPECT_STREQ(m.header.frame_id, "imu_link");
  };
  sub.set_handlers(h);

  Rings rings;
  TelemetryPublisher pub(cfg, demo_names(), rings.records, rings.events);
  pub.start();
  ASSERT_TRUE(sub.wait_for_writers(seconds(10)));
  for (uint64_t c = 0; c < 10; ++c) ASSERT_TRUE(rings.records.try_push(demo(c)));
  ASSERT_TRUE(test::poll_until(
      sub, [&] { return positions.size() == 10 && efforts.size() == 10 && imus.size() == 5; }));
  pub.stop();

  const TelemetryRecord r = demo(0);
  ASSERT_EQ(names[0].size(), r.n_joints);
  // Every sample, the first included, carries the names given at construction.
  for (const auto& n : names) {
    ASSERT_EQ(n.size(), r.n_joints);
    for (std::size_t j = 0; j < n.size(); ++j) EXPECT_EQ(n[j], demo_names().joint_names[j]);
  }
  ASSERT_EQ(positions[0].size(), r.n_joints);
  ASSERT_EQ(efforts[0].size(), r.n_joints);
  for (std::size_t j = 0; j < r.n_joints; ++j) {
    EXPECT_EQ(positions[0][j], r.q_cmd_rad[j]);
    EXPECT_EQ(efforts[0][j], r.tau_ext_Nm[j]);
  }
  const TelemetryRecord r2 = demo(2);
  EXPECT_EQ(imus[1].angular_velocity.x, r2.gyro_radps[0]);
  EXPECT_EQ(imus[1].angular_velocity.y, r2.gyro_radps[1]);
  EXPECT_EQ(imus[1].linear_acceleration.z, r2.accel_mps2[2]);
  // The estimator's tilt as a quaternion, ROS order x, y, z, w; valid, so covariance[0] 0.
  std::array<double, 4> q{};
  tilt_quaternion(r2, q);
  EXPECT_EQ(imus[1].orientation.w, q[0]);
  EXPECT_EQ(imus[1].orientation.x, q[1]);
  EXPECT_EQ(imus[1].orientation.y, q[2]);
  EXPECT_EQ(imus[1].orientation.z, q[3]);
  EXPECT_NE(q[0], 1.0);  // the demo record tilts
  EXPECT_EQ(imus[1].orientation_covariance[0], 0.0);

  // What ROS 2 tools match on: topic names rt/<ns>/..., type names pkg::msg::dds_::Type_.
  EXPECT_EQ(topic_dds_name(TopicId::kRosJointStates, "poise", "poise"), "rt/poise/joint_states");
  EXPECT_EQ(topic_dds_name(TopicId::kRosImu, "poise", "poise"), "rt/poise/imu");
  EXPECT_STREQ(topic_descriptor(TopicId::kRosJointStates)->m_typename,
               "sensor_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(topic_descriptor(TopicId::kRosImu)->m_typename, "sensor_msgs::msg::dds_::Imu_");
}

// ROS 2 joint states are matched by name: a publisher without the names refuses to exist.
TEST(TelemetryPublisher, ros2_joint_states_without_joint_names_are_refused) {
  TelemetryConfig cfg = pub_config();
  cfg.ros2.enabled = true;
  Rings rings;
  EXPECT_THROW(TelemetryPublisher(cfg, TelemetryNames{}, rings.records, rings.events),
               std::invalid_argument);
  cfg.ros2.joint_states = cfg.ros2.external_torque = 0;  // IMU only: no names needed
  EXPECT_NO_THROW(TelemetryPublisher(cfg, TelemetryNames{}, rings.records, rings.events));
}

// No orientation estimate (IMU missing, stale or corrupt): sensor_msgs/Imu's convention.
TEST(TelemetryPublisher, ros2_imu_without_an_orientation_says_so) {
  TelemetryConfig cfg = pub_config();
  cfg.ros2.enabled = true;
  cfg.ros2.imu = 1;
  TelemetrySubscriber sub(sub_config({TopicId::kRosImu}));
  std::vector<sensor_msgs_msg_dds__Imu_> imus;
  SubscriberHandlers h;
  h.ros_imu = [&](const sensor_msgs_msg_dds__Imu_& m) { imus.push_back(m); };
  sub.set_handlers(h);
  Rings rings;
  TelemetryPublisher pub(cfg, demo_names(), rings.records, rings.events);
  pub.start();
  ASSERT_TRUE(sub.wait_for_writers(seconds(10)));
  TelemetryRecord r = demo(0);
  r.estimate_flags &= ~kEstimateOrientationValid;
  ASSERT_TRUE(rings.records.try_push(r));
  ASSERT_TRUE(test::poll_until(sub, [&] { return imus.size() == 1; }));
  pub.stop();
  EXPECT_EQ(imus[0].orientation_covariance[0], -1.0);
  EXPECT_EQ(imus[0].orientation.w, 1.0);
  EXPECT_EQ(imus[0].angular_velocity.x, r.gyro_radps[0]);
}

}  // namespace
}  // namespace poise
