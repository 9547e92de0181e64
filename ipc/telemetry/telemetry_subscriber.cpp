#include "ipc/telemetry/telemetry_subscriber.hpp"

#include <thread>

#include "ipc/telemetry/dds_error.hpp"
#include "ipc/telemetry/dds_participant.hpp"
#include "ipc/telemetry/telemetry_config.hpp"
#include "ipc/telemetry/telemetry_samples.hpp"

namespace poise {
namespace {

constexpr std::size_t idx(TopicId id) { return static_cast<std::size_t>(id); }
constexpr uint32_t kTakeBatch = 256;

void count_seq(TopicStats& s, uint32_t seq) {
  ++s.received;
  if (!s.any) {
    s.any = true;
    s.first_seq = seq;
    s.last_seq = seq;
    return;
  }
  if (seq > s.last_seq) {
    s.gaps += seq - s.last_seq - 1;
    s.last_seq = seq;
  } else {
    ++s.out_of_order;
    if (seq == 0) s.last_seq = 0;  // the publisher restarted
  }
}

template <typename T>
void call(const std::function<void(const T&)>& f, const void* sample) {
  if (f) f(*static_cast<const T*>(sample));
}

}  // namespace

struct TelemetrySubscriber::Impl {
  explicit Impl(const SubscriberConfig& c)
      : config(c), participant(c.domain_id, effective_dds_config(c.dds_config)) {
    std::vector<TopicId> wanted = c.topics;
    if (wanted.empty()) {
      for (TopicId id : kAllTopics) {
        if (!topic_is_ros(id)) wanted.push_back(id);
      }
    }
    waitset = dds_check(dds_create_waitset(participant.handle()), "cannot create waitset");
    guard =
        dds_check(dds_create_guardcondition(participant.handle()), "cannot create guard condition");
    dds_check(dds_waitset_attach(waitset, guard, 0), "cannot attach guard condition");
    for (TopicId id : wanted) {
      if (readers[idx(id)] > 0) continue;
      const std::string name = topic_dds_name(id, c.topic_prefix, c.ros_ns);
      uint32_t depth = c.history_depth;
      if (topic_kind(id) == TopicKind::kEvent) depth = c.event_history;
      QosPtr qos = topic_qos(id, depth);
      const dds_entity_t topic =
          dds_check(dds_create_topic(participant.handle(), topic_descriptor(id), name.c_str(),
                                     nullptr, nullptr),
                    "cannot create topic " + name);
      readers[idx(id)] =
          dds_check(dds_create_reader(participant.handle(), topic, qos.get(), nullptr),
                    "cannot create reader for " + name);
      const dds_entity_t cond = dds_check(dds_create_readcondition(readers[idx(id)], DDS_ANY_STATE),
                                          "cannot create read condition");
      dds_check(dds_waitset_attach(waitset, cond, static_cast<dds_attach_t>(id)),
                "cannot attach read condition");
    }
  }

  std::size_t take_all(TopicId id) {
    const dds_entity_t r = readers[idx(id)];
    if (r <= 0) return 0;
    std::size_t valid = 0;
    for (;;) {
      void* samples[kTakeBatch] = {};
      dds_sample_info_t infos[kTakeBatch];
      const dds_return_t n = dds_take(r, samples, infos, kTakeBatch, kTakeBatch);
      if (n <= 0) break;
      for (int32_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        ++valid;
        dispatch(id, samples[i]);
      }
      dds_return_loan(r, samples, n);
      if (n < static_cast<dds_return_t>(kTakeBatch)) break;
    }
    return valid;
  }

  void dispatch(TopicId id, const void* s) {
    TopicStats& st = stats[idx(id)];
    switch (id) {
      case TopicId::kCurrents:
        count_seq(st, static_cast<const poise_telemetry_Currents*>(s)->seq);
        call(handlers.currents, s);
        break;
      case TopicId::kCommands:
        count_seq(st, static_cast<const poise_telemetry_Commands*>(s)->seq);
        call(handlers.commands, s);
        break;
      case TopicId::kImu:
        count_seq(st, static_cast<const poise_telemetry_Imu*>(s)->seq);
        call(handlers.imu, s);
        break;
      case TopicId::kEstimates:
        count_seq(st, static_cast<const poise_telemetry_Estimates*>(s)->seq);
        call(handlers.estimates, s);
        break;
      case TopicId::kState:
        count_seq(st, static_cast<const poise_telemetry_State*>(s)->seq);
        call(handlers.state, s);
        break;
      case TopicId::kTiming:
        count_seq(st, static_cast<const poise_telemetry_Timing*>(s)->seq);
        call(handlers.timing, s);
        break;
      case TopicId::kEvents:
        count_seq(st, static_cast<const poise_telemetry_Event*>(s)->seq);
        call(handlers.event, s);
        if (handlers.decoded_event) {
          TelemetryEvent e;
          read_sample(*static_cast<const poise_telemetry_Event*>(s), e);
          handlers.decoded_event(e);
        }
        break;
      case TopicId::kStatus:
        // Keep-last 1: skipped status samples are superseded, not lost.
        ++st.received;
        call(handlers.status, s);
        if (handlers.decoded_status) {
          ReceivedStatus r;
          read_sample(*static_cast<const poise_telemetry_Status*>(s), r);
          handlers.decoded_status(r);
        }
        break;
      case TopicId::kRosJointStates:
        ++st.received;
        call(handlers.ros_joint_states, s);
        break;
      case TopicId::kRosImu:
        ++st.received;
        call(handlers.ros_imu, s);
        break;
      case TopicId::kRosExternalTorque:
        ++st.received;
        call(handlers.ros_external_torque, s);
        break;
    }
  }

  SubscriberConfig config;
  DdsParticipant participant;
  dds_entity_t waitset = 0;
  dds_entity_t guard = 0;
  std::array<dds_entity_t, kTopicCount> readers{};
  std::array<TopicStats, kTopicCount> stats{};
  SubscriberHandlers handlers;
};

TelemetrySubscriber::TelemetrySubscriber(const SubscriberConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}

TelemetrySubscriber::~TelemetrySubscriber() = default;

void TelemetrySubscriber::set_handlers(SubscriberHandlers handlers) {
  impl_->handlers = std::move(handlers);
}

std::size_t TelemetrySubscriber::poll(std::chrono::milliseconds timeout) {
  dds_attach_t triggered[kTopicCount + 1];
  const dds_return_t n =
      dds_waitset_wait(impl_->waitset, triggered, kTopicCount + 1, DDS_MSECS(timeout.count()));
  if (n < 0) return 0;
  dds_set_guardcondition(impl_->guard, false);
  std::size_t total = 0;
  // Take from every reader, not just the triggered ones: cheap, and it keeps the readers'
  // queues short when several topics arrive together.
  for (TopicId id : kAllTopics) total += impl_->take_all(id);
  return total;
}

void TelemetrySubscriber::wake() { dds_set_guardcondition(impl_->guard, true); }

bool TelemetrySubscriber::subscribed(TopicId id) const { return impl_->readers[idx(id)] > 0; }

uint32_t TelemetrySubscriber::matched_writers(TopicId id) const {
  const dds_entity_t r = impl_->readers[idx(id)];
  if (r <= 0) return 0;
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(r, &st) < 0) return 0;
  return st.current_count;
}

bool TelemetrySubscriber::wait_for_writers(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool all = true;
    for (TopicId id : kAllTopics) {
      if (subscribed(id) && matched_writers(id) == 0) all = false;
    }
    if (all) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

const TopicStats& TelemetrySubscriber::stats(TopicId id) const { return impl_->stats[idx(id)]; }

}  // namespace poise
