// Ring throughput: one producer thread and one consumer thread on different CPUs move
// kTransfer elements through a 1024-slot queue; items/s is the figure. The same element type,
// capacity, thread set-up and spin policy for every queue: poise's ring (copying pop, and the
// zero-copy peek/release the telemetry thread uses), a cached-index ring (the design of the
// fastest public SPSC queues, written here) and boost::lockfree::spsc_queue.

#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <new>
#include <thread>
#include <vector>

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

// A ring with cached indices, the design of rigtorp/SPSCQueue: a write index and a read
// index, each on its own cache line, and each side keeping a private copy of the other side's
// index, refreshed only when the copy says full (producer) or empty (consumer). So the shared
// index lines move between the cores once per lap of the other side rather than once per
// element. Slots are packed, one slot kept
// free to tell full from empty, and a line of padding either side of the slot array keeps
// neighbouring allocations off its first and last lines.
template <typename T>
class CachedIndexRing {
 public:
  explicit CachedIndexRing(std::size_t capacity) : size_(capacity + 1), slots_(size_ + 2 * kPad) {}
  bool push(const T& v) {
    const std::size_t w = write_.load(std::memory_order_relaxed);
    const std::size_t next = w + 1 == size_ ? 0 : w + 1;
    if (next == read_cached_) {
      read_cached_ = read_.load(std::memory_order_acquire);
      if (next == read_cached_) return false;
    }
    slots_[w + kPad] = v;
    write_.store(next, std::memory_order_release);
    return true;
  }
  bool pop(T& out) {
    const std::size_t r = read_.load(std::memory_order_relaxed);
    if (r == write_cached_) {
      write_cached_ = write_.load(std::memory_order_acquire);
      if (r == write_cached_) return false;
    }
    out = slots_[r + kPad];
    read_.store(r + 1 == size_ ? 0 : r + 1, std::memory_order_release);
    return true;
  }

 private:
  static constexpr std::size_t kPad = (poise::rt::kCacheLine - 1) / sizeof(T) + 1;
  const std::size_t size_;
  std::vector<T> slots_;
  // Each index and each side's private copy of the other's on a line of its own, as in
  // rigtorp/SPSCQueue: the other side's reads of an index never touch the copy beside it.
  alignas(poise::rt::kCacheLine) std::atomic<std::size_t> write_{0};
  alignas(poise::rt::kCacheLine) std::size_t read_cached_ = 0;  // the producer's
  alignas(poise::rt::kCacheLine) std::atomic<std::size_t> read_{0};
  alignas(poise::rt::kCacheLine) std::size_t write_cached_ = 0;  // the consumer's
  char pad_[poise::rt::kCacheLine - sizeof(std::size_t)]{};
};

// The queues behind one shape, so that the transfer loop is the same code for all of them.
// consume(f) takes one element and hands it to f; false when empty.
template <typename T>
struct PoiseQueue {
  poise::rt::SpscRing<T> q{kCapacity};
  bool push(const T& e) { return q.try_push(e); }
  template <typename F>
  bool consume(F&& f) {
    T e;
    if (!q.try_pop(e)) return false;
    f(e);
    return true;
  }
};
// The same ring read in place: what the telemetry thread does.
template <typename T>
struct PoisePeekQueue {
  poise::rt::SpscRing<T> q{kCapacity};
  bool push(const T& e) { return q.try_push(e); }
  template <typename F>
  bool consume(F&& f) {
    const T* e = q.peek();
    if (e == nullptr) return false;
    f(*e);
    q.release();
    return true;
  }
};
template <typename T>
struct CachedIndexQueue {
  CachedIndexRing<T> q{kCapacity};
  bool push(const T& e) { return q.push(e); }
  template <typename F>
  bool consume(F&& f) {
    T e;
    if (!q.pop(e)) return false;
    f(e);
    return true;
  }
};
template <typename T>
struct BoostQueue {
  boost::lockfree::spsc_queue<T, boost::lockfree::capacity<kCapacity>> q;
  bool push(const T& e) { return q.push(e); }
  template <typename F>
  bool consume(F&& f) {
    T e;
    if (!q.pop(e)) return false;
    f(e);
    return true;
  }
};

// Producer on CPU 1, consumer on CPU 0, both spinning on failure: kTransfer elements through
// q, the seconds it took.
template <typename Queue, typename T>
double transfer_seconds(Queue* const q, uint64_t& sum) {
  // A new thread inherits its creator's CPU set. Were the consumer already pinned to CPU 0,
  // the producer would start there, and under SCHED_FIFO (`chrt -f`, the way to measure on
  // a loaded machine) the spinning consumer would never let it run to move itself away.
  unpin();
  // During the transfer the producer uses only what it captured by value: a reference into
  // this stack frame would share a cache line with the consumer's locals and measure false
  // sharing instead of the queue. The start flag is touched once, before the transfer.
  std::atomic<bool> producer_pinned{false};
  const auto t0 = std::chrono::steady_clock::now();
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
  for (uint64_t got = 0; got < kTransfer;) {
    if (q->consume([&sum](const T& e) { sum += e.seq; })) ++got;
  }
  producer.join();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <typename Queue, typename T>
void BM_throughput(benchmark::State& state) {
  auto queue = std::make_unique<Queue>();
  uint64_t sum = 0;
  for (auto _ : state) transfer_seconds<Queue, T>(queue.get(), sum);
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kTransfer));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * kTransfer * sizeof(T)));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The ratios, measured in pairs. Each iteration is one round: every queue moves kTransfer
// elements once, back to back, in an order rotated from round to round, so that a change of
// load or of where the hypervisor runs the two vCPUs (which moves each queue's rate by 1.5x
// from one minute to the next on a shared 2-vCPU machine) falls on all of a round's queues
// alike. A round's ratio is poise's rate over the other's in that round; the counters are the
// medians over the rounds of each queue's rate (M items/s) and of each ratio, and the lowest
// and highest round's ratio as the spread.
template <typename T>
void BM_rings_paired(benchmark::State& state) {
  auto poise = std::make_unique<PoiseQueue<T>>();
  auto peek = std::make_unique<PoisePeekQueue<T>>();
  auto cached = std::make_unique<CachedIndexQueue<T>>();
  auto boost = std::make_unique<BoostQueue<T>>();
  constexpr int kQueues = 4;
  const std::array<std::function<double(uint64_t&)>, kQueues> run = {
      [&](uint64_t& s) { return transfer_seconds<PoiseQueue<T>, T>(poise.get(), s); },
      [&](uint64_t& s) { return transfer_seconds<PoisePeekQueue<T>, T>(peek.get(), s); },
      [&](uint64_t& s) { return transfer_seconds<CachedIndexQueue<T>, T>(cached.get(), s); },
      [&](uint64_t& s) { return transfer_seconds<BoostQueue<T>, T>(boost.get(), s); }};
  std::array<std::vector<double>, kQueues> rate;  // items/s, per round
  std::vector<double> per_cached, per_boost;
  uint64_t sum = 0;
  std::size_t round = 0;
  for (auto _ : state) {
    std::array<double, kQueues> r{};
    for (std::size_t k = 0; k < kQueues; ++k) {
      const std::size_t q = (k + round) % kQueues;
      r[q] = static_cast<double>(kTransfer) / run[q](sum);
    }
    for (std::size_t q = 0; q < kQueues; ++q) rate[q].push_back(r[q]);
    per_cached.push_back(r[0] / r[2]);
    per_boost.push_back(r[0] / r[3]);
    ++round;
  }
  benchmark::DoNotOptimize(sum);
  const char* const names[kQueues] = {"poise_M", "peek_M", "cached_M", "boost_M"};
  for (std::size_t q = 0; q < kQueues; ++q) state.counters[names[q]] = median(rate[q]) / 1e6;
  state.counters["x_cached"] = median(per_cached);
  state.counters["x_cached_lo"] = *std::min_element(per_cached.begin(), per_cached.end());
  state.counters["x_cached_hi"] = *std::max_element(per_cached.begin(), per_cached.end());
  state.counters["x_boost"] = median(per_boost);
  state.counters["x_boost_lo"] = *std::min_element(per_boost.begin(), per_boost.end());
  state.counters["x_boost_hi"] = *std::max_element(per_boost.begin(), per_boost.end());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kQueues * kTransfer));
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
#define POISE_RING_BENCH_ONE(queue, name, bytes)                           \
  BENCHMARK_TEMPLATE(BM_throughput, queue<Element<bytes>>, Element<bytes>) \
      ->Name(name "_throughput/" #bytes "B")                               \
      ->Unit(benchmark::kMillisecond)                                      \
      ->UseRealTime()
#define POISE_RING_BENCH(bytes)                                        \
  POISE_RING_BENCH_ONE(PoiseQueue, "poise_spsc_ring", bytes);          \
  POISE_RING_BENCH_ONE(PoisePeekQueue, "poise_spsc_ring_peek", bytes); \
  POISE_RING_BENCH_ONE(CachedIndexQueue, "cached_index_ring", bytes);  \
  POISE_RING_BENCH_ONE(BoostQueue, "boost_spsc_queue", bytes)
POISE_RING_BENCH(8);
POISE_RING_BENCH(64);
POISE_RING_BENCH(1024);
// Rounds per repetition: enough for a median and a spread, few enough (about 2 s a size on
// this machine) that --benchmark_repetitions can repeat the whole.
constexpr int kPairedRounds = 9;
BENCHMARK_TEMPLATE(BM_rings_paired, Element<8>)
    ->Name("rings_paired/8B")
    ->Iterations(kPairedRounds)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(BM_rings_paired, Element<64>)
    ->Name("rings_paired/64B")
    ->Iterations(kPairedRounds)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(BM_rings_paired, Element<1024>)
    ->Name("rings_paired/1024B")
    ->Iterations(kPairedRounds)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_poise_spsc_ring_push_pop_one_thread);
BENCHMARK(BM_boost_spsc_queue_push_pop_one_thread);
BENCHMARK(BM_poise_mailbox_publish_read);
