#pragma once
// Shared by the telemetry tests: every test process gets its own DDS domain (so tests that
// run at the same time, or a controller running on this machine, never see each other's
// samples), and DDS is pinned to loopback with the shipped configuration.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ipc/telemetry/telemetry_subscriber.hpp"

namespace poise::test {

inline const std::string kLoopbackXml = POISE_DDS_LOOPBACK_XML;

inline uint32_t test_domain() {
  // 1..230: the RTPS port arithmetic allows domain ids up to 232.
  return 1u + static_cast<uint32_t>(getpid()) % 230u;
}

inline void use_loopback() { setenv("POISE_DDS_CONFIG", kLoopbackXml.c_str(), 1); }

// A subscriber on this process's domain over loopback; no topics: every native topic.
inline SubscriberConfig sub_config(std::vector<TopicId> topics = {}) {
  use_loopback();
  SubscriberConfig c;
  c.domain_id = test_domain();
  c.topics = std::move(topics);
  return c;
}

// Polls the subscriber until done() or the timeout. Returns done().
inline bool poll_until(TelemetrySubscriber& sub, const std::function<bool()>& done,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    sub.poll(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace poise::test
