#pragma once
// Lock-free single-producer single-consumer FIFO with a drop counter.
//
// The producer is typically the RT thread (telemetry out) and must never wait: a push into a
// full ring fails at once and is counted in dropped(). Storage is allocated once in the
// constructor; push, peek, release and pop never allocate.
//
// Each slot carries a sequence word that says whose turn it is (Vyukov's bounded queue,
// specialised to one producer and one consumer). Slot i holds position p = i (mod capacity):
// its sequence is p while it waits for the producer, p + 1 once written, p + capacity once
// handed back. So each side looks only at the slot it is about to use, a line it must touch
// anyway to move the element: there is no shared index line bouncing between the cores on
// every element, which is what an index-based ring (boost::lockfree::spsc_queue, or a ring
// with cached indices) pays. The acquire load of the sequence makes the other side's last use
// of the slot visible; the release store hands the slot over.
//
// Where a cache line holds several slots (elements up to 24 B), the consumer hands slots back
// in batches (as B-Queue does): release() ends the read of a slot at once, but the sequence
// stores that give slots back to the producer are made for release_batch() slots together,
// or as soon as peek() finds the ring empty. Handing back one slot at a time there lets the
// producer write the line the consumer is still reading the next slots of, so the line goes
// to and fro between the cores for every slot in it. A consumer that drains the ring (every
// consumer in poise does) holds nothing back once it is idle; while it is reading, up to
// release_batch() - 1 slots it has finished with are not yet free for the producer.
//
// Larger slots each start on a line of their own (no line holds parts of two slots) and are
// handed back one by one, at release(): the consumer then writes every line of the slot, the
// sequence word in the first and one byte in each further one. A line the consumer has only
// read is shared between the two cores, and the producer's next write to it must first
// invalidate the consumer's copy; a line the consumer has written moves back to the producer
// whole, in one transfer. That write made 64 B elements move about 1.5x faster
// (docs/realtime.md); it costs the consumer one store a line.
//
// Each side's position (and the producer's drop count) lives on cache lines of its own, two
// lines apart: the adjacent-line prefetcher of x86 cores fetches lines in aligned pairs, so one
// line of padding is not enough to keep a write by one side off the other side's line.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <type_traits>

namespace poise::rt {

inline constexpr std::size_t kCacheLine = 64;
// What one side writes and the other must not share: the pair of lines the prefetcher moves.
inline constexpr std::size_t kFalseSharingSpan = 2 * kCacheLine;

template <typename T>
class SpscRing final {
  static_assert(std::is_trivially_copyable_v<T>, "ring elements are copied as bytes");

  // A slot of at most half a line stays packed (the batched hand-back keeps its line moving
  // whole); a larger one starts on a line of its own, so that no line holds two slots that
  // the two sides use at once, and its size is a whole number of lines.
  struct Packed {
    std::atomic<uint64_t> seq;
    T value;
  };
  static constexpr std::size_t kSlotAlign =
      2 * sizeof(Packed) <= kCacheLine ? alignof(std::atomic<uint64_t>) : kCacheLine;
  struct alignas(kSlotAlign) Slot {
    std::atomic<uint64_t> seq;  // 64-bit: never wraps in practice
    T value;
  };

 public:
  // Slots handed back together: at most this many, and at most a sixteenth of the capacity,
  // so that a small ring stays exact (a ring of 16 slots or fewer hands back every slot at
  // once) and a large one holds back at most 1/16 of its slots. Only slots of at most half a
  // line are handed back in batches: there a line holds several slots, and handing them back
  // one by one passes the line to the producer and back for each. A larger slot is handed back
  // as soon as it is read, every line of it written by the consumer (see above).
  static constexpr std::size_t kMaxReleaseBatch = kSlotAlign < kCacheLine ? 16 : 1;

  // Not RT-safe (allocates). capacity is rounded up to a power of two, at least 2.
  explicit SpscRing(std::size_t capacity) {
    if (capacity < 2) capacity = 2;
    std::size_t c = 1;
    while (c < capacity) c <<= 1;
    if (c > (std::size_t{1} << 30)) throw std::invalid_argument("SpscRing: capacity too large");
    mask_ = c - 1;
    release_batch_ = std::clamp<std::size_t>(c / 16, 1, kMaxReleaseBatch);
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
  // Slots the consumer hands back together (see above): 1 up to kMaxReleaseBatch.
  std::size_t release_batch() const { return release_batch_; }

  // RT-safe, wait-free, producer only. False (and one more drop counted) when the slot the
  // push needs has not been handed back: capacity elements unread, or fewer with read slots
  // still in the consumer's batch.
  [[nodiscard]] bool try_push(const T& value) {
    const uint64_t head = producer_.position.load(std::memory_order_relaxed);
    Slot& slot = slots_[head & mask_];
    if (slot.seq.load(std::memory_order_acquire) != head) {
      producer_.dropped.store(producer_.dropped.load(std::memory_order_relaxed) + 1,
                              std::memory_order_relaxed);
      return false;
    }
    slot.value = value;
    slot.seq.store(head + 1, std::memory_order_release);
    producer_.position.store(head + 1, std::memory_order_release);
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

  // Zero-copy consumer: the oldest element in place, or nullptr when the ring is empty (and
  // then every slot already read is handed back to the producer). The element stays the
  // consumer's (the producer cannot overwrite it) until release(); read it straight from the
  // slot instead of copying it out first. Consumer only, RT-safe.
  [[nodiscard]] const T* peek() {
    const uint64_t tail = consumer_.position.load(std::memory_order_relaxed);
    const Slot& slot = slots_[tail & mask_];
    if (slot.seq.load(std::memory_order_acquire) != tail + 1) {
      hand_back(tail);
      return nullptr;
    }
    return &slot.value;
  }

  // Ends the read of the slot peek() returned; the slot goes back to the producer with its
  // batch. Only after a peek() that returned an element, and once per such peek(). Consumer
  // only, RT-safe.
  void release() {
    const uint64_t tail = consumer_.position.load(std::memory_order_relaxed) + 1;
    consumer_.position.store(tail, std::memory_order_release);
    if (tail - consumer_.handed_back >= release_batch_) hand_back(tail);
  }

  // Either side: pushes refused because the ring was full, since construction.
  uint64_t dropped() const { return producer_.dropped.load(std::memory_order_relaxed); }

  // Either side: the number of elements pushed and not yet released, exact when both sides
  // are idle. Reads the consumer's position first: positions only grow, so the result is
  // never negative.
  std::size_t size_approx() const {
    const uint64_t popped = consumer_.position.load(std::memory_order_acquire);
    const uint64_t pushed = producer_.position.load(std::memory_order_acquire);
    return static_cast<std::size_t>(pushed - popped);
  }

 private:
  // Gives the slots of positions [handed_back, tail) back to the producer. Every read of them
  // is done: each slot's release store publishes the end of its read to the producer's
  // acquire load of that slot's sequence.
  void hand_back(uint64_t tail) {
    const uint64_t lap = capacity();
    for (uint64_t p = consumer_.handed_back; p != tail; ++p) {
      Slot& slot = slots_[p & mask_];
      if constexpr (sizeof(Slot) > kCacheLine) write_each_further_line(slot);
      slot.seq.store(p + lap, std::memory_order_release);
    }
    consumer_.handed_back = tail;
  }

  // One byte in each line of the slot after the first (which holds the sequence word), so
  // that the consumer has written every line it hands back (see the top of this file). The
  // bytes are the element's (or the slot's padding): its read is over, the producer writes
  // it next, and the release store of the sequence orders these stores before that write.
  static void write_each_further_line(Slot& slot) {
    auto* const bytes = reinterpret_cast<unsigned char*>(&slot);
    for (std::size_t last = 2 * kCacheLine - 1; last < sizeof(Slot); last += kCacheLine) {
      bytes[last] = 0;
    }
  }

  struct AlignedDelete {
    void operator()(Slot* p) const { ::operator delete[](p, std::align_val_t{kCacheLine}); }
  };
  // Written by the producer only; position is read by size_approx(), dropped by dropped().
  struct alignas(kFalseSharingSpan) Producer {
    std::atomic<uint64_t> position{0};  // next position to write
    std::atomic<uint64_t> dropped{0};
  };
  // Written by the consumer only; position is read by size_approx().
  struct alignas(kFalseSharingSpan) Consumer {
    std::atomic<uint64_t> position{0};  // next position to read
    uint64_t handed_back = 0;           // positions below it are the producer's again
  };

  // Read-only after construction, read by both sides: lines of their own, never invalidated.
  alignas(kFalseSharingSpan) std::size_t mask_ = 0;
  std::size_t release_batch_ = 1;
  std::unique_ptr<Slot[], AlignedDelete> slots_;
  Producer producer_;
  Consumer consumer_;
  char pad_[kFalseSharingSpan]{};  // keep a neighbour's writes off the consumer's pair of lines
};

}  // namespace poise::rt
