#pragma once
#include <cstddef>
// Start-up of the real-time thread: memory locking, stack prefault, CPU pinning, SCHED_FIFO.
//
// Called on the RT thread itself, before its loop. A request the kernel cannot satisfy for
// lack of privilege (a laptop, a container, no CAP_SYS_NICE / CAP_IPC_LOCK) is not fatal:
// the thread runs on the normal scheduler and the returned status says so, once, for the log
// and for telemetry. A request that is wrong (a priority outside 1..99, a CPU the process may
// not use) is a configuration error.

#include <string>

namespace poise::rt {

// Every thread's stack, set as the process default before any thread starts (the RT thread,
// the IO threads, telemetry's and Cyclone DDS's own). mlockall locks and populates each
// thread's whole stack, and glibc's default (RLIMIT_STACK, 8 MiB) made twelve threads hold
// 96 MiB locked; 512 KiB covers the RT thread's prefaulted 256 KiB twice over.
inline constexpr std::size_t kThreadStackBytes = 512 * 1024;
// Not RT-safe: call first in main, before any thread is created. False if refused.
bool set_default_thread_stack(std::size_t bytes = kThreadStackBytes);

// The allocator's behaviour for a process whose memory is locked, set first in main, before any
// thread exists (glibc gives a thread an arena of its own at its first allocation, and the
// settings bind only arenas made after them):
// - one arena (M_ARENA_MAX 1): every thread's freed memory goes back to the one heap that every
//   thread allocates from. With an arena per thread, Cyclone DDS's receive thread kept its own:
//   each time discovery traffic filled a 1 MiB receive buffer it took the next one from its
//   arena's top while the last was still live, and with trimming off the arena kept each
//   high-water step (about 1 MiB every hundred monitors discovered and lost). The RT thread
//   never allocates, so one arena's lock is never on its path.
// - no trimming (M_TRIM_THRESHOLD -1): freed memory stays, so an allocation later needs no page
//   fault of a locked page, and the heap is never shrunk (no munmap/madvise of the process's
//   pages while the loop runs).
// - no mmap chunks (M_MMAP_MAX 0): a large allocation comes from the heap too, instead of an
//   mmap of its own that its free would unmap.
// Returns false if glibc refused one of them.
bool set_rt_malloc_options();

struct RtConfig {
  int priority = 80;         // SCHED_FIFO priority, 1..99; 0 = stay on SCHED_OTHER
  int cpu = -1;              // CPU to pin the RT thread to; -1 = no pinning
  bool lock_memory = true;   // mlockall(MCL_CURRENT | MCL_FUTURE)
  int prefault_stack_kib = 256;
  // SCHED_FIFO priority of the telemetry thread, which drains the loop's telemetry ring: 0 =
  // the normal scheduler; else 1..99 and below `priority`, so that the loop always preempts
  // it. Under the normal scheduler, anything at a real-time priority (and a heavily loaded
  // machine) can keep it off the CPU for longer than the ring holds, and records are dropped.
  int telemetry_priority = 0;
};

struct RtStatus {
  std::string policy = "SCHED_OTHER";  // "SCHED_FIFO" or "SCHED_OTHER"
  int priority = 0;                    // the priority in effect
  int cpu = -1;                        // the CPU pinned to, -1 if not pinned
  bool mlocked = false;
  bool degraded = false;  // something requested could not be had (see message)
  std::string message;    // one plain sentence per missing privilege; empty when all granted
};

// Throws ConfigError (file "command line" or the given source) for a wrong request.
void validate_rt_config(const RtConfig& config, const std::string& source);

// Not RT-safe; call once on the RT thread before its loop. The allocator's settings are not
// among its requests: they come first in main (set_rt_malloc_options).
RtStatus apply_rt_config(const RtConfig& config);

// Not RT-safe. Puts the calling thread on SCHED_FIFO at priority (1..99), or leaves it on the
// normal scheduler (0). A refusal for lack of privilege is not fatal: the status says so.
RtStatus apply_fifo_priority(int priority);

// Whether cpu is one the calling thread may run on.
bool cpu_allowed(int cpu);

// Not RT-safe. Removes cpu from the calling thread's affinity (threads it creates later
// inherit that), unless it is the only CPU left. Returns whether it did.
bool keep_off_cpu(int cpu);

}  // namespace poise::rt
