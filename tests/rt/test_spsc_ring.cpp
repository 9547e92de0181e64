#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "rt/spsc_ring.hpp"

namespace poise::rt {
namespace {

struct Element {
  uint64_t seq;
  uint64_t check;  // a function of seq, so a torn or stale slot is caught
  double payload[6];
};

// Small enough that a line holds two slots: handed back in batches.
struct SmallElement {
  uint64_t seq;
  uint64_t check;
};

uint64_t check_of(uint64_t seq) { return seq * 0x9E3779B97F4A7C15ull ^ 0xD1B54A32D192ED03ull; }

TEST(SpscRing, rounds_capacity_up_to_a_power_of_two) {
  SpscRing<int> r(5);
  EXPECT_EQ(r.capacity(), 8u);
  SpscRing<int> tiny(0);
  EXPECT_EQ(tiny.capacity(), 2u);
}

// Slots of at most half a line are packed, several to a line; larger ones each start a line
// and take whole lines, so that no line holds parts of two slots.
TEST(SpscRing, slots_over_half_a_line_start_a_line_and_small_ones_are_packed) {
  const auto addr = [](const void* p) { return reinterpret_cast<std::uintptr_t>(p); };
  SpscRing<Element> big(8);
  SpscRing<SmallElement> small(8);
  ASSERT_TRUE(big.try_push(Element{}) && big.try_push(Element{}));
  ASSERT_TRUE(small.try_push(SmallElement{}) && small.try_push(SmallElement{}));
  const Element* b0 = big.peek();
  big.release();
  const Element* b1 = big.peek();
  const SmallElement* s0 = small.peek();
  small.release();
  const SmallElement* s1 = small.peek();
  const std::uintptr_t big_stride = addr(b1) - addr(b0);
  EXPECT_EQ(big_stride % kCacheLine, 0u);
  EXPECT_GE(big_stride, sizeof(Element) + sizeof(uint64_t));
  EXPECT_EQ((addr(b0) - sizeof(uint64_t)) % kCacheLine, 0u) << "the sequence word starts it";
  EXPECT_EQ(addr(s1) - addr(s0), sizeof(SmallElement) + sizeof(uint64_t));
}

TEST(SpscRing, fifo_order_and_drop_counter_when_full) {
  SpscRing<int> r(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.try_push(i));
  EXPECT_FALSE(r.try_push(99));
  EXPECT_FALSE(r.try_push(100));
  EXPECT_EQ(r.dropped(), 2u);
  EXPECT_EQ(r.size_approx(), 4u);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(r.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(r.try_pop(v));
  EXPECT_TRUE(r.try_push(5));
  ASSERT_TRUE(r.try_pop(v));
  EXPECT_EQ(v, 5);
}

// Many laps round a tiny ring, fill level varying: each slot's turn-taking sequence has to
// stay right lap after lap. Checked against a plain counter model.
TEST(SpscRing, many_laps_keep_order_size_and_drops_exact) {
  SpscRing<uint64_t> r(4);
  uint64_t next_in = 0, next_out = 0, drops = 0;
  for (int step = 0; step < 5000; ++step) {
    const int pushes = step % 6;      // 0..5: sometimes more than fit
    const int pops = (step * 7) % 5;  // 0..4
    for (int k = 0; k < pushes; ++k) {
      if (next_in - next_out < 4) {
        ASSERT_TRUE(r.try_push(next_in++));
      } else {
        ASSERT_FALSE(r.try_push(12345));
        ++drops;
      }
    }
    for (int k = 0; k < pops; ++k) {
      uint64_t v = 0;
      if (next_out < next_in) {
        ASSERT_TRUE(r.try_pop(v));
        ASSERT_EQ(v, next_out++);
      } else {
        ASSERT_FALSE(r.try_pop(v));
      }
    }
    ASSERT_EQ(r.size_approx(), next_in - next_out);
  }
  EXPECT_EQ(r.dropped(), drops);
  EXPECT_GT(next_out, 4000u);  // many laps really happened
}

TEST(SpscRing, release_batch_is_a_sixteenth_of_the_capacity_up_to_its_maximum) {
  EXPECT_EQ(SpscRing<int>(16).release_batch(), 1u);
  EXPECT_EQ(SpscRing<int>(64).release_batch(), 4u);
  EXPECT_EQ(SpscRing<int>(1024).release_batch(), SpscRing<int>::kMaxReleaseBatch);
  EXPECT_EQ(SpscRing<int>(1 << 16).release_batch(), SpscRing<int>::kMaxReleaseBatch);
  EXPECT_EQ(SpscRing<int>::kMaxReleaseBatch, 16u);
  EXPECT_EQ(SpscRing<SmallElement>::kMaxReleaseBatch, 16u);  // 24 B slots: two in a line
  EXPECT_EQ(SpscRing<Element>(1024).release_batch(), 1u);    // 72 B slots: one at a time
}

// Read slots go back to the producer a batch at a time, or all at once when peek() finds the
// ring empty; until then a push that needs one is refused and counted as a drop.
TEST(SpscRing, read_slots_go_back_in_batches_or_when_the_consumer_finds_the_ring_empty) {
  SpscRing<int> r(64);
  const int batch = static_cast<int>(r.release_batch());
  ASSERT_EQ(batch, 4);
  for (int i = 0; i < 64; ++i) ASSERT_TRUE(r.try_push(i));
  int v = -1;
  for (int i = 0; i < batch - 1; ++i) {
    ASSERT_TRUE(r.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_EQ(r.size_approx(), 64u - 3u);  // read is read, handed back or not
  EXPECT_FALSE(r.try_push(100));         // three slots read, none handed back yet
  EXPECT_EQ(r.dropped(), 1u);
  ASSERT_TRUE(r.try_pop(v));  // the fourth release hands back the batch of four
  EXPECT_EQ(v, 3);
  for (int i = 0; i < batch; ++i) EXPECT_TRUE(r.try_push(64 + i));
  EXPECT_FALSE(r.try_push(101));
  EXPECT_EQ(r.dropped(), 2u);
  // Drain: every element in order, and the empty peek at the end hands back the rest.
  for (int i = batch; i < 64 + batch; ++i) {
    ASSERT_TRUE(r.try_pop(v));
    ASSERT_EQ(v, i);
  }
  EXPECT_EQ(r.peek(), nullptr);
  for (int i = 0; i < 64; ++i) EXPECT_TRUE(r.try_push(i)) << i;
  EXPECT_FALSE(r.try_push(102));
  EXPECT_EQ(r.dropped(), 3u);
}

// Many laps round a ring that hands back in batches, against a model of the batch rule: a
// push succeeds exactly while pushed - handed_back < capacity, where handed_back catches up
// with the reads every release_batch() reads and whenever a pop finds the ring empty.
TEST(SpscRing, many_laps_with_batched_hand_back_match_the_model_exactly) {
  SpscRing<uint64_t> r(64);
  const uint64_t cap = r.capacity(), batch = r.release_batch();
  ASSERT_GT(batch, 1u);
  uint64_t next_in = 0, next_out = 0, handed = 0, drops = 0;
  for (int step = 0; step < 20000; ++step) {
    const int pushes = (step * 13) % 23;  // 0..22: sometimes more than fit
    const int pops = (step * 7) % 19;     // 0..18
    for (int k = 0; k < pushes; ++k) {
      if (next_in - handed < cap) {
        ASSERT_TRUE(r.try_push(next_in++)) << "step " << step;
      } else {
        ASSERT_FALSE(r.try_push(12345)) << "step " << step;
        ++drops;
      }
    }
    for (int k = 0; k < pops; ++k) {
      uint64_t v = 0;
      if (next_out < next_in) {
        ASSERT_TRUE(r.try_pop(v));
        ASSERT_EQ(v, next_out++);
        if (next_out - handed >= batch) handed = next_out;
      } else {
        ASSERT_FALSE(r.try_pop(v));
        handed = next_out;
      }
    }
    ASSERT_EQ(r.size_approx(), next_in - next_out);
  }
  EXPECT_EQ(r.dropped(), drops);
  EXPECT_GT(drops, 1000u);         // full often
  EXPECT_GT(next_out, 100 * cap);  // many laps really happened
}

// Two threads, small ring so that it is full and empty often: every element that was pushed
// successfully arrives exactly once, in order, intact; pushes that failed are exactly the
// drops counted.
TEST(SpscRing, two_threads_deliver_every_accepted_element_in_order) {
  constexpr uint64_t kPushes = 400'000;
  SpscRing<Element> ring(64);
  uint64_t accepted = 0;
  std::atomic<bool> done{false};

  std::thread producer([&] {
    for (uint64_t s = 0; s < kPushes; ++s) {
      Element e{s, check_of(s), {}};
      for (int k = 0; k < 6; ++k) e.payload[k] = static_cast<double>(s + k);
      if (ring.try_push(e)) ++accepted;
    }
    done.store(true, std::memory_order_release);
  });

  uint64_t received = 0, last_seq = 0, bad = 0;
  bool first = true;
  Element e{};
  for (;;) {
    if (ring.try_pop(e)) {
      if (e.check != check_of(e.seq)) ++bad;
      for (int k = 0; k < 6; ++k) {
        if (e.payload[k] != static_cast<double>(e.seq + k)) ++bad;
      }
      if (!first && e.seq <= last_seq) ++bad;
      first = false;
      last_seq = e.seq;
      ++received;
    } else if (done.load(std::memory_order_acquire) && ring.size_approx() == 0) {
      break;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(received, accepted);
  EXPECT_EQ(accepted + ring.dropped(), kPushes);
}

// Lossless hand-off: the producer retries until accepted, so every sequence number must
// arrive, consecutively, each with its check word.
template <class E>
void expect_lossless_hand_off(SpscRing<E>& ring, uint64_t count) {
  std::thread producer([&] {
    for (uint64_t s = 0; s < count; ++s) {
      E e{};
      e.seq = s;
      e.check = check_of(s);
      while (!ring.try_push(e)) std::this_thread::yield();
    }
  });
  uint64_t expected = 0, bad = 0;
  E e{};
  while (expected < count) {
    if (ring.try_pop(e)) {
      if (e.seq != expected || e.check != check_of(e.seq)) ++bad;
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(expected, count);
}

TEST(SpscRing, two_threads_lossless_with_retry_checks_every_element) {
  SpscRing<Element> ring(1024);
  expect_lossless_hand_off(ring, 1'000'000);
}

// The same with elements whose slots are handed back in batches of 16 (and whenever the
// consumer finds the ring empty): the producer must never write a slot the consumer has not
// handed back. Run under ThreadSanitizer by scripts/test.sh.
TEST(SpscRing, two_threads_small_elements_handed_back_in_batches_arrive_intact) {
  SpscRing<SmallElement> ring(1024);
  ASSERT_EQ(ring.release_batch(), 16u);
  expect_lossless_hand_off(ring, 1'000'000);
}

TEST(SpscRing, peek_shows_the_oldest_element_in_place_until_release) {
  SpscRing<int> r(4);
  EXPECT_EQ(r.peek(), nullptr);
  ASSERT_TRUE(r.try_push(1));
  ASSERT_TRUE(r.try_push(2));
  const int* p = r.peek();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(*p, 1);
  EXPECT_EQ(r.peek(), p);  // peeking again takes nothing
  EXPECT_EQ(r.size_approx(), 2u);
  r.release();
  EXPECT_EQ(r.size_approx(), 1u);
  p = r.peek();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(*p, 2);
  r.release();
  EXPECT_EQ(r.peek(), nullptr);
}

// A peeked slot is still the consumer's: a full ring refuses the push that would overwrite it.
TEST(SpscRing, a_peeked_slot_is_not_overwritten_before_release) {
  SpscRing<int> r(2);
  ASSERT_TRUE(r.try_push(10));
  ASSERT_TRUE(r.try_push(11));
  const int* p = r.peek();
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(r.try_push(12));
  EXPECT_EQ(*p, 10);
  EXPECT_EQ(r.dropped(), 1u);
  r.release();
  EXPECT_TRUE(r.try_push(12));
  int v = 0;
  ASSERT_TRUE(r.try_pop(v));
  EXPECT_EQ(v, 11);
  ASSERT_TRUE(r.try_pop(v));
  EXPECT_EQ(v, 12);
}

// The same in a ring that hands back in batches: a slot read and released is still not
// overwritten before its batch goes back, and the one peeked never is.
TEST(SpscRing, a_peeked_slot_in_a_batching_ring_is_not_overwritten_before_release) {
  SpscRing<int> r(64);
  for (int i = 0; i < 64; ++i) ASSERT_TRUE(r.try_push(i));
  int v = 0;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(r.try_pop(v));
  const int* p = r.peek();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(*p, 3);
  EXPECT_FALSE(r.try_push(99));
  EXPECT_EQ(*p, 3);
  r.release();  // the batch of four goes back
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.try_push(64 + i));
  EXPECT_FALSE(r.try_push(99));
  p = r.peek();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(*p, 4);
}

// Two threads, the consumer reading every element in its slot (peek) and handing it back
// (release): each arrives once, in order and intact, while the producer is writing the other
// slots of a small ring. Run under ThreadSanitizer by scripts/test.sh.
TEST(SpscRing, two_threads_peek_release_reads_every_element_intact_in_place) {
  constexpr uint64_t kCount = 100'000;
  SpscRing<Element> ring(64);
  uint64_t refused = 0;  // the producer's own count of full-ring pushes
  std::thread producer([&] {
    for (uint64_t s = 0; s < kCount; ++s) {
      Element e{s, check_of(s), {}};
      for (int k = 0; k < 6; ++k) e.payload[k] = static_cast<double>(s * 3 + k);
      while (!ring.try_push(e)) {
        ++refused;
        std::this_thread::yield();
      }
    }
  });
  uint64_t expected = 0, bad = 0;
  while (expected < kCount) {
    const Element* e = ring.peek();
    if (e == nullptr) {
      std::this_thread::yield();  // a loaded machine: let the producer run
      continue;
    }
    if (e->seq != expected || e->check != check_of(e->seq)) ++bad;
    for (int k = 0; k < 6; ++k) {
      if (e->payload[k] != static_cast<double>(e->seq * 3 + k)) ++bad;
    }
    // Read again after the checks: had the producer been let into the slot, this would differ.
    if (e->seq != expected) ++bad;
    ring.release();
    ++expected;
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(ring.peek(), nullptr);
  EXPECT_EQ(ring.dropped(), refused);
}

// Reading in place with batched hand-back, on a ring small enough (64 slots, batches of 4)
// that the producer waits on the consumer's batches all the time. Run under ThreadSanitizer.
TEST(SpscRing, two_threads_small_elements_peek_release_in_batches_read_in_place) {
  constexpr uint64_t kCount = 200'000;
  SpscRing<SmallElement> ring(64);
  ASSERT_EQ(ring.release_batch(), 4u);
  uint64_t refused = 0;
  std::thread producer([&] {
    for (uint64_t s = 0; s < kCount; ++s) {
      while (!ring.try_push(SmallElement{s, check_of(s)})) {
        ++refused;
        std::this_thread::yield();
      }
    }
  });
  uint64_t expected = 0, bad = 0;
  while (expected < kCount) {
    const SmallElement* e = ring.peek();
    if (e == nullptr) {
      std::this_thread::yield();
      continue;
    }
    if (e->seq != expected || e->check != check_of(e->seq)) ++bad;
    if (e->seq != expected) ++bad;  // read again: the producer must not have been let in
    ring.release();
    ++expected;
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(ring.peek(), nullptr);
  EXPECT_EQ(ring.dropped(), refused);
}

}  // namespace
}  // namespace poise::rt
