#include "rt/poised/push_event_log.hpp"

#include <gtest/gtest.h>

#include "rt/alloc_counter.hpp"

namespace poise {
namespace {

Estimate estimate(bool onset, bool active, int8_t sagittal_dir) {
  Estimate e;
  e.push_onset = onset;
  e.push_active = active;
  e.sagittal_dir = sagittal_dir;
  e.region = PushRegion::kR1;
  e.magnitude = MagnitudeClass::kMedium;
  return e;
}

TEST(PushEventLog, push_onsets_are_logged_without_allocating) {
  PushEventLog log;
  for (int i = 0; i < 10; ++i) log.record(estimate(false, false, 0), i);
  rt::AllocScope scope;
  for (int i = 0; i < PushEventLog::kMaxEvents + 5; ++i) log.record(estimate(true, true, 0), i);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(log.count(), PushEventLog::kMaxEvents);
  EXPECT_EQ(log.dropped(), 5u);
  EXPECT_EQ(log.event(0).region, PushRegion::kR1);
  EXPECT_EQ(log.event(0).t_ns, 0);
  EXPECT_EQ(log.event(1).t_ns, 1);
}

// The event keeps what the estimate said while the push was active: on the cycle the push
// ends the estimate still holds the region, but its direction is the instantaneous one again.
TEST(PushEventLog, an_event_keeps_the_active_pushs_direction_after_it_ends) {
  PushEventLog log;
  log.record(estimate(true, true, 1), 0);
  for (int i = 1; i < 6; ++i) log.record(estimate(false, true, 1), i);
  for (int i = 6; i < 9; ++i) log.record(estimate(false, false, 0), i);
  ASSERT_EQ(log.count(), 1);
  EXPECT_TRUE(log.event(0).classified);
  EXPECT_EQ(log.event(0).sagittal_dir, 1);
  EXPECT_EQ(log.event(0).magnitude, MagnitudeClass::kMedium);
}

TEST(PushEventLog, a_withdrawn_push_stays_in_the_log_marked_as_a_foot_slip) {
  PushEventLog log;
  Estimate e = estimate(true, false, 0);
  e.push_onset_ns = 42;
  log.record(e, 50);
  e = estimate(false, true, 0);
  e.flags = kEstFootSlip;
  log.record(e, 51);
  ASSERT_EQ(log.count(), 1);
  EXPECT_EQ(log.event(0).t_ns, 42);  // the estimator's onset time, not the cycle's
  EXPECT_TRUE(log.event(0).foot_slip);
}

}  // namespace
}  // namespace poise
