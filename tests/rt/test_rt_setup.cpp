#include "rt/rt_setup.hpp"

#include <gtest/gtest.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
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

// The number of arenas malloc_info lists (one <heap> element each).
int malloc_arenas() {
  char* text = nullptr;
  std::size_t size = 0;
  FILE* f = open_memstream(&text, &size);
  if (f == nullptr || malloc_info(0, f) != 0) return -1;
  std::fclose(f);
  int n = 0;
  for (const char* p = text; (p = std::strstr(p, "<heap nr=")) != nullptr; ++p) ++n;
  std::free(text);
  return n;
}

// Run in a process of its own, with no thread before it: what poised's main does first. The
// exit code has one bit per setting that did not take.
int malloc_options_in_fresh_process() {
  int failed = set_rt_malloc_options() ? 0 : 1;
  // A new thread's first allocation: with M_ARENA_MAX 1 it comes from the main arena; without
  // it, glibc makes the thread an arena of its own.
  std::thread([] {
    void* volatile p = std::malloc(64);
    std::free(p);
  }).join();
  if (malloc_arenas() != 1) failed |= 2;
  // 1 MiB in blocks below the default mmap threshold, so from the heap's top whatever M_MMAP_MAX
  // says; freeing them all would trim the heap (give the pages back) past the default
  // threshold. Before any mmapped block is freed: that raises glibc's thresholds.
  constexpr int kBlocks = 16;
  char* blocks[kBlocks];
  for (auto& b : blocks) b = static_cast<char*>(std::malloc(64u << 10));
  const std::size_t heap_before = mallinfo2().arena;
  for (int i = kBlocks - 1; i >= 0; --i) std::free(blocks[i]);
  if (mallinfo2().arena < heap_before) failed |= 8;
  // 8 MiB, far above the default mmap threshold (128 KiB): from the heap, not an mmap.
  char* volatile big = static_cast<char*>(std::malloc(8u << 20));
  big[0] = 1;
  if (mallinfo2().hblks != 0) failed |= 4;
  std::free(big);
  return failed;
}

TEST(RtSetup, malloc_options_give_one_arena_no_mmap_and_no_trim) {
  // "threadsafe" runs the statement in a newly started copy of the test binary, before any
  // other test's threads have left arenas behind.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(malloc_options_in_fresh_process()), testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace poise::rt
