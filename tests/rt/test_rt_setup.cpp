#include "rt/rt_setup.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <thread>

#include "rt/config_error.hpp"

namespace poise::rt {
namespace {

TEST(RtSetup, priority_outside_fifo_range_is_a_config_error_naming_the_value) {
  RtConfig c;
  c.priority = 120;
  try {
    validate_rt_config(c, "command line");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "priority");
    EXPECT_NE(std::string(e.what()).find("120"), std::string::npos);
  }
}

TEST(RtSetup, telemetry_priority_must_be_in_range_and_below_the_loops) {
  RtConfig c;
  c.priority = 80;
  c.telemetry_priority = 60;
  EXPECT_NO_THROW(validate_rt_config(c, "poised.yaml"));
  c.telemetry_priority = 0;  // the normal scheduler, whatever the loop's
  EXPECT_NO_THROW(validate_rt_config(c, "poised.yaml"));
  for (int p : {80, 90, 120, -1}) {
    c.telemetry_priority = p;
    try {
      validate_rt_config(c, "poised.yaml");
      FAIL() << "no error for " << p;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "telemetry_priority");
      EXPECT_NE(std::string(e.what()).find(std::to_string(p)), std::string::npos) << e.what();
    }
  }
  c.priority = 0;  // a loop on the normal scheduler: telemetry may not be above it
  c.telemetry_priority = 10;
  EXPECT_THROW(validate_rt_config(c, "poised.yaml"), ConfigError);
}

TEST(RtSetup, apply_fifo_priority_sets_the_calling_thread_or_says_why_not) {
  RtStatus s, normal;
  int policy = -1;
  sched_param p{};
  std::thread t([&] {
    normal = apply_fifo_priority(0);
    s = apply_fifo_priority(5);
    pthread_getschedparam(pthread_self(), &policy, &p);
  });
  t.join();
  EXPECT_EQ(normal.policy, "SCHED_OTHER");
  EXPECT_FALSE(normal.degraded);
  if (s.policy == "SCHED_FIFO") {
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(p.sched_priority, 5);
  } else {
    EXPECT_EQ(policy, SCHED_OTHER);
    EXPECT_TRUE(s.degraded);
    EXPECT_NE(s.message.find("SCHED_FIFO"), std::string::npos);
  }
}

TEST(RtSetup, cpu_the_process_may_not_use_is_a_config_error) {
  RtConfig c;
  c.cpu = 4000;
  EXPECT_THROW(validate_rt_config(c, "command line"), ConfigError);
  c.cpu = 0;
  EXPECT_NO_THROW(validate_rt_config(c, "command line"));
}

// Whatever the privileges, apply either gets what it asked for or says plainly why not.
TEST(RtSetup, apply_reports_what_it_got_or_why_not) {
  RtStatus s;
  std::thread t([&] {
    RtConfig c;
    c.priority = 10;
    c.cpu = 0;
    c.lock_memory = false;  // do not lock the whole test binary's memory
    s = apply_rt_config(c);
  });
  t.join();
  if (s.policy == "SCHED_FIFO") {
    EXPECT_EQ(s.priority, 10);
  } else {
    EXPECT_TRUE(s.degraded);
    EXPECT_NE(s.message.find("SCHED_FIFO"), std::string::npos);
  }
  if (s.cpu != 0) {
    EXPECT_NE(s.message.find("CPU"), std::string::npos);
  }
  EXPECT_FALSE(s.mlocked);
}

}  // namespace
}  // namespace poise::rt
