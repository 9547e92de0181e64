#pragma once
// Lock-free single-producer single-consumer FIFO with a drop counter.
//
// The producer is typically the RT thread (telemetry out) and must never wait: a push into a
// full ring fails at once and is counted in dropped(). Storage is allocated once in the
// constructor; push and pop never allocate.
//
// Each slot carries a sequence word that says whose turn it is (Vyukov's bounded queue,
// specialised to one producer and one consumer). Slot i holds position p = i (mod capacity):
// its sequence is p while it waits for the producer, p + 1 once written, p + capacity once
// read. So each side looks only at the slot it is about to use, a line it must touch anyway
// to move the element: there is no shared index line bouncing between the cores on every
// element, which is what an index-based ring (boost::lockfree::spsc_queue, or a ring with
// cached indices) pays, and what dominates for small elements (measured against boost:
// figures in docs/results.md §1.2). The acquire load of the sequence makes the other side's last
// use of the slot visible; the release store hands the slot over.
//
// Each side's position lives on a cache line of its own, as does the drop counter; the
// counts each side publishes there are read only by size_approx(), off the hot path.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <type_traits>

namespace poise::rt {

inline constexpr std::size_t kCacheLine = 64;

template <typename T>
class SpscRing final {
  static_assert(std::is_trivially_copyable_v<T>, "ring elements are copied as bytes");

 public:
  // Not RT-safe (allocates). capacity is rounded up to a power of two, at least 2.
  explicit SpscRing(std::size_t capacity) {
    if (capacity < 2) capacity = 2;
    std::size_t c = 1;
    while (c < capacity) c <<= 1;
    if (c > (std::size_t{1} << 30)) throw std::invalid_argument("SpscRing: capacity too large");
    mask_ = c - 1;
    slots_.reset(
        static_cast<Slot*>(::operator new[](c * sizeof(Slot), std::align_val_t{kCacheLine})));
    for (std::size_t i = 0; i < c; ++i) {
      new (&slots_[i]) Slot{};
      slots_[i].seq.store(i, std::memory_order_relaxed);
    }
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;
  SpscRing(SpscRing&&) = delete;
  SpscRing& operator=(SpscRing&&) = delete;

  std::size_t capacity() const { return mask_ + 1; }

  // RT-safe, producer only. False (and one more drop counted) when the ring is full.
  [[nodiscard]] bool try_push(const T& value) {
    const uint64_t head = producer_.position;
    Slot& slot = slots_[head & mask_];
    // Not yet read since the producer's previous lap: full.
    if (slot.seq.load(std::memory_order_acquire) != head) {
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return false;
    }
    slot.value = value;
    slot.seq.store(head + 1, std::memory_order_release);
    producer_.position = head + 1;
    producer_.count.store(head + 1, std::memory_order_release);
    return true;
  }

  // RT-safe, consumer only. False when the ring is empty. A copying peek() + release().
  [[nodiscard]] bool try_pop(T& out) {
    const T* const p = peek();
    if (p == nullptr) return false;
    out = *p;
    release();
    return true;
  }

  // Zero-copy consumer: the oldest element in place, or nullptr when the ring is empty. The
  // element stays the consumer's (the producer cannot overwrite it) until release(); read it
  // straight from the slot instead of copying it out first. Consumer only, RT-safe.
  [[nodiscard]] const T* peek() const {
    const uint64_t tail = consumer_.position;
    const Slot& slot = slots_[tail & mask_];
    if (slot.seq.load(std::memory_order_acquire) != tail + 1) return nullptr;
    return &slot.value;
  }

  // Hands the slot peek() returned back to the producer. Only after a peek() that returned
  // an element, and once per such peek(). Consumer only, RT-safe.
  void release() {
    const uint64_t tail = consumer_.position;
    slots_[tail & mask_].seq.store(tail + capacity(), std::memory_order_release);
    consumer_.position = tail + 1;
    consumer_.count.store(tail + 1, std::memory_order_release);
  }

  // Either side: pushes refused because the ring was full, since construction.
  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

  // Either side: the number of queued elements, exact when both sides are idle. Reads the
  // pops first: pushes only grow, so the result is never negative.
  std::size_t size_approx() const {
    const uint64_t popped = consumer_.count.load(std::memory_order_acquire);
    const uint64_t pushed = producer_.count.load(std::memory_order_acquire);
    return static_cast<std::size_t>(pushed - popped);
  }

 private:
  // A large element is moved line by line; starting its slot on a line of its own keeps the
  // producer, writing the next slot, off the line the consumer is still reading. A small one
  // is left packed: padding it to a line would multiply the lines moved per element.
  static constexpr std::size_t kSlotAlign =
      sizeof(T) >= 4 * kCacheLine ? kCacheLine : alignof(std::atomic<uint64_t>);
  struct alignas(kSlotAlign) Slot {
    std::atomic<uint64_t> seq;  // 64-bit: never wraps in practice
    T value;
  };
  struct AlignedDelete {
    void operator()(Slot* p) const { ::operator delete[](p, std::align_val_t{kCacheLine}); }
  };
  // One side's private position and the count it publishes for size_approx(); a line each.
  struct alignas(kCacheLine) Side {
    uint64_t position = 0;
    std::atomic<uint64_t> count{0};
  };

  // Read-only after construction, read by both sides: a line of its own, never invalidated.
  alignas(kCacheLine) std::size_t mask_ = 0;
  std::unique_ptr<Slot[], AlignedDelete> slots_;
  Side producer_;  // head: next position to write
  Side consumer_;  // tail: next position to read
  alignas(kCacheLine) std::atomic<uint64_t> dropped_{0};
  char pad_[kCacheLine - sizeof(std::atomic<uint64_t>)]{};  // keep neighbours off our line
};

}  // namespace poise::rt
