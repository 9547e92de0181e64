#include "rt/rt_setup.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>

#include "rt/config_error.hpp"

namespace poise::rt {
namespace {

void add_message(RtStatus& s, const std::string& m) {
  s.degraded = true;
  if (!s.message.empty()) s.message += " ";
  s.message += m;
}

// Touch the stack pages the loop will use, so that the first deep call does not page-fault.
__attribute__((noinline)) void prefault_stack(int kib) {
  constexpr int kMaxKib = 4096;
  if (kib <= 0) return;
  if (kib > kMaxKib) kib = kMaxKib;
  // Only as deep as asked (a fixed kMaxKib array would need a 4 MiB stack whatever kib is).
  auto* pages = static_cast<volatile unsigned char*>(__builtin_alloca(kib * 1024));
  for (int i = 0; i < kib * 1024; i += 4096) pages[i] = 0;
  // Keep the writes: the compiler may not prove the array dead.
  asm volatile("" : : "r"(pages) : "memory");  // NOLINT
}

void set_fifo_priority(int priority, RtStatus& s) {
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (rc == 0) {
    s.policy = "SCHED_FIFO";
    s.priority = priority;
  } else {
    add_message(s, "SCHED_FIFO priority " + std::to_string(priority) + " refused (" +
                       std::strerror(rc) +
                       "): running on the normal scheduler; grant CAP_SYS_NICE or "
                       "raise LimitRTPRIO.");
  }
}

void check_priority(int priority, const std::string& source, const char* field) {
  const int max_prio = sched_get_priority_max(SCHED_FIFO);
  const int min_prio = sched_get_priority_min(SCHED_FIFO);
  if (priority != 0 && (priority < min_prio || priority > max_prio)) {
    throw ConfigError(source, field,
                      std::to_string(priority) + " is outside SCHED_FIFO's range " +
                          std::to_string(min_prio) + ".." + std::to_string(max_prio) +
                          " (0 keeps the normal scheduler)");
  }
}

}  // namespace

bool cpu_allowed(int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return false;
  return CPU_ISSET(cpu, &set);
}

bool keep_off_cpu(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
  if (pthread_getaffinity_np(pthread_self(), sizeof(set), &set) != 0) return false;
  if (!CPU_ISSET(cpu, &set) || CPU_COUNT(&set) < 2) return false;
  CPU_CLR(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
}

void validate_rt_config(const RtConfig& c, const std::string& source) {
  check_priority(c.priority, source, "priority");
  check_priority(c.telemetry_priority, source, "telemetry_priority");
  // The loop must preempt telemetry, whatever the CPUs: on one CPU, or with the loop unpinned,
  // a telemetry thread at the loop's priority or above would delay cycles.
  if (c.telemetry_priority != 0 && c.telemetry_priority >= c.priority) {
    throw ConfigError(source, "telemetry_priority",
                      std::to_string(c.telemetry_priority) + " is not below the loop's priority " +
                          std::to_string(c.priority) +
                          ": the loop must preempt telemetry (0 keeps telemetry on the normal "
                          "scheduler)");
  }
  if (c.cpu != -1 && !cpu_allowed(c.cpu)) {
    cpu_set_t set;
    CPU_ZERO(&set);
    sched_getaffinity(0, sizeof(set), &set);
    std::string allowed;
    for (int i = 0; i < CPU_SETSIZE; ++i) {
      if (!CPU_ISSET(i, &set)) continue;
      if (!allowed.empty()) allowed.push_back(',');
      allowed.append(std::to_string(i));
    }
    throw ConfigError(source, "cpu",
                      std::to_string(c.cpu) + " is not a CPU this process may use (allowed: " +
                          allowed + ")");
  }
  if (c.prefault_stack_kib < 0 || c.prefault_stack_kib > 4096) {
    throw ConfigError(source, "prefault_stack_kib", "must be within 0..4096");
  }
}

bool set_default_thread_stack(std::size_t bytes) {
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return false;
  const bool ok = pthread_attr_setstacksize(&attr, bytes) == 0 &&
                  pthread_setattr_default_np(&attr) == 0;
  pthread_attr_destroy(&attr);
  return ok;
}

bool set_rt_malloc_options() {
  // mallopt returns 1 on success.
  const bool arenas = mallopt(M_ARENA_MAX, 1) == 1;
  const bool trim = mallopt(M_TRIM_THRESHOLD, -1) == 1;
  const bool mmap = mallopt(M_MMAP_MAX, 0) == 1;
  return arenas && trim && mmap;
}

RtStatus apply_rt_config(const RtConfig& c) {
  RtStatus s;
  if (c.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      s.mlocked = true;
    } else {
      add_message(s, std::string("mlockall failed (") + std::strerror(errno) +
                         "): memory is not locked; grant CAP_IPC_LOCK or raise LimitMEMLOCK.");
    }
  }
  prefault_stack(c.prefault_stack_kib);

  if (c.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(c.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc == 0) {
      s.cpu = c.cpu;
    } else {
      add_message(s, "pinning to CPU " + std::to_string(c.cpu) + " failed (" +
                         std::strerror(rc) + "): the thread is not pinned.");
    }
  }

  if (c.priority > 0) set_fifo_priority(c.priority, s);
  return s;
}

RtStatus apply_fifo_priority(int priority) {
  RtStatus s;
  if (priority > 0) set_fifo_priority(priority, s);
  return s;
}

}  // namespace poise::rt
