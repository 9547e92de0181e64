// Ring throughput: one producer thread and one consumer thread on different CPUs move
// kTransfer elements through a 1024-slot queue; items/s is the figure. The same
// element type, capacity, thread set-up and spin policy for poise's ring and for
// boost::lockfree::spsc_queue, the reference.

#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <cstdint>
#include <memory>
#include <thread>

#include "rt/mailbox.hpp"
#include "rt/spsc_ring.hpp"

namespace {

template <int Bytes>
struct Element {
  uint64_t seq;
  unsigned char payload[Bytes - sizeof(uint64_t)];
};
template <>
struct Element<8> {
  uint64_t seq;
};
static_assert(sizeof(Element<64>) == 64);

constexpr uint64_t kTransfer = 1 << 21;
constexpr std::size_t kCapacity = 1024;

void pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu % static_cast<int>(std::thread::hardware_concurrency()), &set);
  pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
}

void unpin() {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (unsigned c = 0; c < std::thread::hardware_concurrency(); ++c) CPU_SET(c, &set);
  pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
}

// The two queues behind one shape, so that the transfer loop is the same code for both.
template <typename T>
struct PoiseQueue {
  poise::rt::SpscRing<T> q{kCapacity};
  bool push(const T& e) { return q.try_push(e); }
  bool pop(T& e) { return q.try_pop(e); }
};
template <typename T>
struct BoostQueue {
  boost::lockfree::spsc_queue<T, boost::lockfree::capacity<kCapacity>> q;
  bool push(const T& e) { return q.push(e); }
  bool pop(T& e) { return q.pop(e); }
};

// Producer on CPU 1, consumer on CPU 0, both spinning on failure; kTransfer elements.
template <typename Queue, typename T>
void BM_throughput(benchmark::State& state) {
  auto queue = std::make_unique<Queue>();
  uint64_t sum = 0;
  Queue* const q = queue.get();
  for (auto _ : state) {
    // A new thread inherits its creator's CPU set. Were the consumer already pinned to CPU 0,
    // the producer would start there, and under SCHED_FIFO (`chrt -f`, the way to measure on
    // a loaded machine) the spinning consumer would never let it run to move itself away.
    unpin();
    // During the transfer the producer uses only what it captured by value: a reference into
    // this stack frame would share a cache line with the consumer's locals and measure false
    // sharing instead of the queue. The start flag is touched once, before the transfer.
    std::atomic<bool> producer_pinned{false};
    std::thread producer([q, &producer_pinned] {
      pin(1);
      producer_pinned.store(true, std::memory_order_release);
      T e{};
      for (uint64_t s = 0; s < kTransfer; ++s) {
        e.seq = s;
        while (!q->push(e)) {
        }
      }
    });
    // yield, not spin: a same-priority FIFO producer sharing our CPU gets to run and move.
    while (!producer_pinned.load(std::memory_order_acquire)) std::this_thread::yield();
    pin(0);
    T e{};
    for (uint64_t got = 0; got < kTransfer;) {
      if (q->pop(e)) {
        sum += e.seq;
        ++got;
      }
    }
    producer.join();
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kTransfer));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * kTransfer * sizeof(T)));
}

// Single-thread cost of one push and one pop: what the RT thread pays per telemetry sample.
void BM_poise_spsc_ring_push_pop_one_thread(benchmark::State& state) {
  poise::rt::SpscRing<Element<64>> ring(kCapacity);
  Element<64> e{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ring.try_push(e));
    benchmark::DoNotOptimize(ring.try_pop(e));
  }
}

void BM_boost_spsc_queue_push_pop_one_thread(benchmark::State& state) {
  boost::lockfree::spsc_queue<Element<64>, boost::lockfree::capacity<kCapacity>> q;
  Element<64> e{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.push(e));
    benchmark::DoNotOptimize(q.pop(e));
  }
}

void BM_poise_mailbox_publish_read(benchmark::State& state) {
  poise::rt::Mailbox<Element<64>> m;
  Element<64> e{};
  for (auto _ : state) {
    m.publish(e);
    benchmark::DoNotOptimize(m.read(e));
  }
}

}  // namespace

// Element sizes: 8 B (an index or a timestamp: the queue's own overhead dominates), 64 B (one
// cache line: a sensor sample), 1 KiB (a telemetry record: copying dominates).
#define POISE_RING_BENCH(bytes)                                                            \
  BENCHMARK_TEMPLATE(BM_throughput, PoiseQueue<Element<bytes>>, Element<bytes>)            \
      ->Name("poise_spsc_ring_throughput/" #bytes "B")                                   \
      ->Unit(benchmark::kMillisecond)                                                      \
      ->UseRealTime();                                                                     \
  BENCHMARK_TEMPLATE(BM_throughput, BoostQueue<Element<bytes>>, Element<bytes>)            \
      ->Name("boost_spsc_queue_throughput/" #bytes "B")                                  \
      ->Unit(benchmark::kMillisecond)                                                      \
      ->UseRealTime()
POISE_RING_BENCH(8);
POISE_RING_BENCH(64);
POISE_RING_BENCH(1024);
BENCHMARK(BM_poise_spsc_ring_push_pop_one_thread);
BENCHMARK(BM_boost_spsc_queue_push_pop_one_thread);
BENCHMARK(BM_poise_mailbox_publish_read);
