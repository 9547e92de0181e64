#include "ipc/telemetry/telemetry_publisher.hpp"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ipc/telemetry/dds_error.hpp"
#include "ipc/telemetry/dds_participant.hpp"
#include "ipc/telemetry/telemetry_samples.hpp"
#include "estimators/push/estimate_names.hpp"
#include "policy/balance/policy_names.hpp"
#include "poise_telemetry.h"
#include "ros2_msgs.h"

namespace poise {
namespace {

constexpr std::size_t idx(TopicId id) { return static_cast<std::size_t>(id); }

int64_t clock_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// A string list as an IDL sequence<string>, pointing into storage this object owns.
struct StringSeq {
  std::vector<std::string> strings;
  std::vector<char*> ptrs;

  void assign(const std::vector<std::string>& from) {
    strings = from;
    ptrs.clear();
    for (std::string& s : strings) ptrs.push_back(s.data());
  }
  dds_sequence_string view(std::size_t max_len) {
    dds_sequence_string q{};
    q._length = static_cast<uint32_t>(std::min(max_len, ptrs.size()));
    q._maximum = q._length;
    q._buffer = ptrs.empty() ? nullptr : ptrs.data();
    q._release = false;
    return q;
  }
};

// ROS 2 JointStates are matched by name against the URDF: never publish them without.
bool check_names(const TelemetryConfig& c, const TelemetryNames& n) {
  if (c.enabled && c.ros2.enabled && (c.ros2.joint_states > 0 || c.ros2.external_torque > 0) &&
      n.joint_names.empty()) {
    throw std::invalid_argument("telemetry: ROS 2 joint states need the URDF joint names");
  }
  return true;
}

// A code's name table, from the estimator's or the policy's own to_string.
template <typename Enum>
std::vector<std::string> code_names(int count) {
  std::vector<std::string> v;
  for (int i = 0; i < count; ++i) v.emplace_back(to_string(static_cast<Enum>(i)));
  return v;
}

}  // namespace

struct TelemetryPublisher::Impl {
  Impl(const TelemetryConfig& c, const TelemetryNames& n, rt::SpscRing<TelemetryRecord>& r,
       rt::SpscRing<TelemetryEvent>& e)
      : config(c),
        names(n),
        records(r),
        events(e),
        participant(check_names(c, n) && c.enabled ? std::make_unique<DdsParticipant>(c.domain_id,
                                                                 effective_dds_config(c.dds_config))
                              : nullptr) {
    decimation[idx(TopicId::kCurrents)] = c.decimation.currents;
    decimation[idx(TopicId::kCommands)] = c.decimation.commands;
    decimation[idx(TopicId::kImu)] = c.decimation.imu;
    decimation[idx(TopicId::kEstimates)] = c.decimation.estimates;
    decimation[idx(TopicId::kState)] = c.decimation.state;
    decimation[idx(TopicId::kTiming)] = c.decimation.timing;
    decimation[idx(TopicId::kEvents)] = 1;
    decimation[idx(TopicId::kStatus)] = 1;
    if (c.ros2.enabled) {
      decimation[idx(TopicId::kRosJointStates)] = c.ros2.joint_states;
      decimation[idx(TopicId::kRosImu)] = c.ros2.imu;
      decimation[idx(TopicId::kRosExternalTorque)] = c.ros2.external_torque;
    }
    for (TopicId id : kAllTopics) {
      // Disabled: no participant, no writers; the thread still drains the rings so that the
      // RT side's pushes keep succeeding.
      if (!participant || decimation[idx(id)] == 0) continue;
      const std::string name = topic_dds_name(id, c.topic_prefix, c.ros2.ns);
      const uint32_t depth = topic_kind(id) == TopicKind::kEvent ? c.event_history : 1;
      QosPtr qos = topic_qos(id, depth);
      topics[idx(id)] = dds_check(dds_create_topic(participant->handle(), topic_descriptor(id),
                                                   name.c_str(), qos.get(), nullptr),
                                  "cannot create topic " + name);
      writers[idx(id)] =
          dds_check(dds_create_writer(participant->handle(), topics[idx(id)], qos.get(), nullptr),
                    "cannot create writer for " + name);
    }
    ros_names.assign(names.joint_names);
    joint_names.assign(names.joint_names);
    joint_labels.assign(names.joint_labels);
    channel_names.assign(names.channel_names);
    state_names.assign(code_names<BalanceState>(kBalanceStateCount));
    reason_names.assign(code_names<TransitionReason>(kTransitionReasonCount));
    region_names.assign(code_names<PushRegion>(kPushRegionCount));
    magnitude_names.assign(code_names<MagnitudeClass>(kMagnitudeClassCount));
    height_names.assign(code_names<PushHeight>(kPushHeightCount));
    safe_names.assign(names.safe_reason_names);
    ros_position.assign(kMaxJoints, 0.0);
    ros_effort.assign(kMaxJoints, 0.0);
    ros_frame_id = c.ros2.imu_frame_id;
    ros_empty_frame_id.assign(1, '\0');
  }

  bool due(TopicId id, uint64_t cycle) const {
    const uint32_t n = decimation[idx(id)];
    return writers[idx(id)] > 0 && n > 0 && cycle % n == 0;
  }

  void write(TopicId id, const void* sample) {
    if (writers[idx(id)] <= 0) return;
    const dds_return_t rc = dds_write(writers[idx(id)], sample);
    if (rc < 0) {
      write_errors.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    ++seq[idx(id)];
    per_topic[idx(id)].fetch_add(1, std::memory_order_relaxed);
    if (topic_kind(id) == TopicKind::kPerCycle) {
      samples_published.fetch_add(1, std::memory_order_relaxed);
    }
  }

  void stamp(int64_t t_ns, builtin_interfaces_msg_dds__Time_& t) const {
    const int64_t wall = t_ns + mono_to_wall_ns;
    t.sec = static_cast<int32_t>(wall / 1000000000);
    t.nanosec = static_cast<uint32_t>(wall % 1000000000);
  }

  void publish(const TelemetryRecord& r) {
    const uint64_t c = r.cycle;
    if (due(TopicId::kCurrents, c)) {
      fill_sample(r, seq[idx(TopicId::kCurrents)], currents);
      write(TopicId::kCurrents, &currents);
    }
    if (due(TopicId::kCommands, c)) {
      fill_sample(r, seq[idx(TopicId::kCommands)], commands);
      write(TopicId::kCommands, &commands);
    }
    if (due(TopicId::kImu, c)) {
      fill_sample(r, seq[idx(TopicId::kImu)], imu);
      write(TopicId::kImu, &imu);
    }
    if (due(TopicId::kEstimates, c)) {
      fill_sample(r, seq[idx(TopicId::kEstimates)], estimates);
      write(TopicId::kEstimates, &estimates);
    }
    if (due(TopicId::kState, c)) {
      fill_sample(r, seq[idx(TopicId::kState)], state);
      write(TopicId::kState, &state);
    }
    if (due(TopicId::kTiming, c)) {
      fill_sample(r, seq[idx(TopicId::kTiming)], records.dropped(), events.dropped(), timing);
      write(TopicId::kTiming, &timing);
    }
    const bool js = due(TopicId::kRosJointStates, c);
    const bool tq = due(TopicId::kRosExternalTorque, c);
    if (js || tq) {
      // Names and values line up: a joint without a name is not published (the constructor
      // refuses ROS 2 topics without joint names).
      const std::size_t n = std::min<std::size_t>({r.n_joints, kMaxJoints, ros_names.ptrs.size()});
      sensor_msgs_msg_dds__JointState_ m{};
      stamp(r.t_ns, m.header.stamp);
      m.header.frame_id = ros_empty_frame_id.data();
      m.name = ros_names.view(n);
      if (js) {
        for (std::size_t j = 0; j < n; ++j) ros_position[j] = r.q_cmd_rad[j];
        m.position = double_seq(ros_position, n);
        write(TopicId::kRosJointStates, &m);
      }
      if (tq) {
        m.position = double_seq(ros_position, 0);
        for (std::size_t j = 0; j < n; ++j) ros_effort[j] = r.tau_ext_Nm[j];
        m.effort = double_seq(ros_effort, n);
        write(TopicId::kRosExternalTorque, &m);
      }
    }
    if (due(TopicId::kRosImu, c)) {
      sensor_msgs_msg_dds__Imu_ m{};
      stamp(r.t_ns, m.header.stamp);
      m.header.frame_id = ros_frame_id.data();
      if ((r.estimate_flags & kEstimateOrientationValid) != 0) {
        std::array<double, 4> q{};
        tilt_quaternion(r, q);
        m.orientation = {q[1], q[2], q[3], q[0]};
      } else {
        // sensor_msgs/Imu's convention for "no orientation estimate".
        m.orientation = {0.0, 0.0, 0.0, 1.0};
        m.orientation_covariance[0] = -1.0;
      }
      m.angular_velocity = {r.gyro_radps[0], r.gyro_radps[1], r.gyro_radps[2]};
      m.linear_acceleration = {r.accel_mps2[0], r.accel_mps2[1], r.accel_mps2[2]};
      write(TopicId::kRosImu, &m);
    }
  }

  static dds_sequence_double double_seq(std::vector<double>& v, std::size_t n) {
    dds_sequence_double q{};
    q._length = static_cast<uint32_t>(n);
    q._maximum = q._length;
    q._buffer = n == 0 ? nullptr : v.data();
    q._release = false;
    return q;
  }

  // Returns true if anything was taken from either ring.
  bool drain() {
    bool any = false;
    TelemetryEvent e;
    while (events.try_pop(e)) {
      any = true;
      if (writers[idx(TopicId::kEvents)] > 0) {
        fill_sample(e, seq[idx(TopicId::kEvents)], event);
        write(TopicId::kEvents, &event);
        events_published.fetch_add(1, std::memory_order_relaxed);
      }
    }
    // Published straight from the ring's slot: a record is ~900 bytes, and the slot stays
    // ours until release().
    for (uint32_t n = 0; n < config.max_batch; ++n) {
      const TelemetryRecord* r = records.peek();
      if (r == nullptr) break;
      any = true;
      publish(*r);
      records.release();
      records_popped.fetch_add(1, std::memory_order_relaxed);
    }
    return any;
  }

  void take_pending_status() {
    std::lock_guard<std::mutex> lock(status_mutex);
    if (!status_dirty) return;
    status = pending_status;
    status_dirty = false;
    status_changed = true;
  }

  void publish_status(bool final_status) {
    if (writers[idx(TopicId::kStatus)] <= 0) return;
    poise_telemetry_Status s{};
    s.t_ns = clock_ns(CLOCK_MONOTONIC);
    s.status_seq = status_seq++;
    s.realtime = status.realtime;
    s.sched_policy = status.sched_policy.data();
    s.priority = status.priority;
    s.cpu = status.cpu;
    s.mlocked = status.mlocked;
    s.rate_hz = status.rate_hz;
    s.message = status.message.data();
    s.joint_names = joint_names.view(joint_names.ptrs.size());
    s.joint_labels = joint_labels.view(joint_labels.ptrs.size());
    s.channel_names = channel_names.view(channel_names.ptrs.size());
    s.policy_state_names = state_names.view(state_names.ptrs.size());
    s.transition_reason_names = reason_names.view(reason_names.ptrs.size());
    s.region_names = region_names.view(region_names.ptrs.size());
    s.magnitude_names = magnitude_names.view(magnitude_names.ptrs.size());
    s.push_height_names = height_names.view(height_names.ptrs.size());
    s.safe_reason_names = safe_names.view(safe_names.ptrs.size());
    s.link_health = status.link_health.data();
    link_names.assign(status.link_counter_names);
    s.link_counter_names = link_names.view(link_names.ptrs.size());
    s.link_counter_values._length =
        static_cast<uint32_t>(std::min(status.link_counter_values.size(), link_names.ptrs.size()));
    s.link_counter_values._maximum = s.link_counter_values._length;
    s.link_counter_values._buffer =
        status.link_counter_values.empty() ? nullptr : status.link_counter_values.data();
    s.link_counter_values._release = false;
    s.records_popped = records_popped.load(std::memory_order_relaxed);
    s.ring_drops = records.dropped();
    s.event_drops = events.dropped();
    s.samples_published = samples_published.load(std::memory_order_relaxed);
    static_assert(sizeof(s.topic_published) / sizeof(s.topic_published[0]) == kTopicCount);
    for (std::size_t i = 0; i < per_topic.size(); ++i) {
      s.topic_published[i] = per_topic[i].load(std::memory_order_relaxed);
    }
    s.final_status = final_status;
    write(TopicId::kStatus, &s);
    status_published.fetch_add(1, std::memory_order_relaxed);
    status_changed = false;
  }

  TelemetryConfig config;
  TelemetryNames names;
  rt::SpscRing<TelemetryRecord>& records;
  rt::SpscRing<TelemetryEvent>& events;
  std::unique_ptr<DdsParticipant> participant;  // null when telemetry is disabled
  std::array<dds_entity_t, kTopicCount> topics{};
  std::array<dds_entity_t, kTopicCount> writers{};
  std::array<uint32_t, kTopicCount> decimation{};
  std::array<uint32_t, kTopicCount> seq{};  // next sequence number per topic

  // Telemetry-thread-owned scratch samples.
  poise_telemetry_Currents currents{};
  poise_telemetry_Commands commands{};
  poise_telemetry_Imu imu{};
  poise_telemetry_Estimates estimates{};
  poise_telemetry_State state{};
  poise_telemetry_Timing timing{};
  poise_telemetry_Event event{};
  StringSeq ros_names, joint_names, joint_labels, channel_names;
  StringSeq state_names, reason_names, region_names, magnitude_names, height_names, safe_names,
      link_names;
  std::vector<double> ros_position, ros_effort;
  std::string ros_frame_id, ros_empty_frame_id;
  int64_t mono_to_wall_ns = 0;

  std::mutex status_mutex;
  TelemetryStatus pending_status;  // guarded by status_mutex
  bool status_dirty = false;       // guarded by status_mutex
  TelemetryStatus status;          // telemetry thread's copy
  bool status_changed = false;
  uint64_t status_seq = 0;

  std::atomic<uint64_t> paced_sleeps{0};
  std::atomic<uint64_t> records_popped{0}, events_published{0}, samples_published{0},
      write_errors{0}, status_published{0};
  std::array<std::atomic<uint64_t>, kTopicCount> per_topic{};
};

TelemetryPublisher::TelemetryPublisher(const TelemetryConfig& config, const TelemetryNames& names,
                                       rt::SpscRing<TelemetryRecord>& records,
                                       rt::SpscRing<TelemetryEvent>& events)
    : impl_(std::make_unique<Impl>(config, names, records, events)) {}

TelemetryPublisher::~TelemetryPublisher() { stop(); }

void TelemetryPublisher::start(int fifo_priority) {
  if (running_.load(std::memory_order_acquire)) return;
  stop_requested_.store(false, std::memory_order_release);
  impl_->mono_to_wall_ns = clock_ns(CLOCK_REALTIME) - clock_ns(CLOCK_MONOTONIC);
  running_.store(true, std::memory_order_release);
  std::atomic<bool> scheduled{false};
  thread_ = std::thread([this, fifo_priority, &scheduled] {
    pthread_setname_np(pthread_self(), kThreadName);
    thread_status_ = rt::apply_fifo_priority(fifo_priority);
    scheduled.store(true, std::memory_order_release);
    run();
  });
  while (!scheduled.load(std::memory_order_acquire)) std::this_thread::yield();
}

rt::RtStatus TelemetryPublisher::thread_status() const { return thread_status_; }

void TelemetryPublisher::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    stop_requested_.store(true, std::memory_order_release);
  }
  wake_cv_.notify_all();
  thread_.join();
  running_.store(false, std::memory_order_release);
}

void TelemetryPublisher::set_status(const TelemetryStatus& status) {
  {
    std::lock_guard<std::mutex> lock(impl_->status_mutex);
    impl_->pending_status = status;
    impl_->status_dirty = true;
  }
  // Not running: publish now from this thread, so the status is there before start().
  if (!running_.load(std::memory_order_acquire)) {
    impl_->take_pending_status();
    impl_->publish_status(false);
  }
}

void TelemetryPublisher::run() {
  using Clock = std::chrono::steady_clock;
  const auto status_period = std::chrono::milliseconds(impl_->config.status_period_ms);
  const auto poll_period = std::chrono::microseconds(impl_->config.poll_period_us);
  auto next_status = Clock::now();
  // On SCHED_FIFO the thread runs ahead of every normal-scheduler thread on its CPU (the IO
  // threads among them): after a stall it would drain the whole backlog in one burst. So it
  // sleeps after every drain, records left or not, and holds the CPU for at most one drain
  // (max_batch records) at a time; it still drains max_batch records per poll_period.
  const bool paced = thread_status_.policy == "SCHED_FIFO";
  while (!stop_requested_.load(std::memory_order_acquire)) {
    const bool any = impl_->drain();
    impl_->take_pending_status();
    const auto now = Clock::now();
    if (impl_->status_changed || now >= next_status) {
      impl_->publish_status(false);
      next_status = now + status_period;
    }
    if (any && paced) impl_->paced_sleeps.fetch_add(1, std::memory_order_relaxed);
    if (!any || paced) {
      std::unique_lock<std::mutex> lock(wake_mutex_);
      wake_cv_.wait_for(lock, poll_period,
                        [this] { return stop_requested_.load(std::memory_order_acquire); });
    }
  }
  // Whatever the RT thread queued before stop() still goes out, then the last word.
  while (impl_->drain()) {
  }
  impl_->take_pending_status();
  impl_->publish_status(true);
}

TelemetryPublisherStats TelemetryPublisher::stats() const {
  TelemetryPublisherStats s;
  s.records_popped = impl_->records_popped.load(std::memory_order_relaxed);
  s.paced_sleeps = impl_->paced_sleeps.load(std::memory_order_relaxed);
  s.events_published = impl_->events_published.load(std::memory_order_relaxed);
  s.samples_published = impl_->samples_published.load(std::memory_order_relaxed);
  s.write_errors = impl_->write_errors.load(std::memory_order_relaxed);
  s.status_published = impl_->status_published.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < s.per_topic.size(); ++i) {
    s.per_topic[i] = impl_->per_topic[i].load(std::memory_order_relaxed);
  }
  return s;
}

uint32_t TelemetryPublisher::matched_readers(TopicId id) const {
  const dds_entity_t w = impl_->writers[idx(id)];
  if (w <= 0) return 0;
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(w, &st) < 0) return 0;
  return st.current_count;
}

std::vector<TopicId> TelemetryPublisher::published_topics() const {
  std::vector<TopicId> v;
  for (TopicId id : kAllTopics) {
    if (impl_->writers[idx(id)] > 0) v.push_back(id);
  }
  return v;
}

const TelemetryConfig& TelemetryPublisher::config() const { return impl_->config; }

bool TelemetryPublisher::wait_for_readers(std::chrono::milliseconds timeout,
                                          const std::vector<TopicId>& topics) const {
  std::vector<TopicId> wanted = topics;
  if (wanted.empty()) {
    for (TopicId id : kAllTopics) {
      if (impl_->writers[idx(id)] > 0 && !topic_is_ros(id)) wanted.push_back(id);
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool all = true;
    for (TopicId id : wanted) all = all && matched_readers(id) > 0;
    if (all) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace poise
