#pragma once
// The pushes the estimator detected during a run, for poised's report (events, with latency to
// the true push in simulation). Fed every cycle's record on the RT thread, so it keeps them in
// a fixed array: record() never allocates; a run with more pushes than fit counts the rest.

#include <array>
#include <cstdint>

#include "estimators/push/estimate.hpp"

namespace poise {

struct DetectedPush {
  int64_t t_ns = 0;
  PushRegion region = PushRegion::kNone;
  MagnitudeClass magnitude = MagnitudeClass::kNone;
  int8_t sagittal_dir = 0;
  int8_t coronal_dir = 0;
  double push_Nm = 0;
  bool classified = false;  // the estimator decided region and class (it takes a window)
  bool foot_slip = false;   // withdrawn: the estimator recognised a foot slip, not a push
  bool withdrawn = false;   // withdrawn: no larger than the onset threshold (kEstWithdrawn)
};

class PushEventLog final {
 public:
  static constexpr int kMaxEvents = 1024;

  // RT-safe. est: this cycle's estimate; t_ns: the cycle's loop time.
  void record(const Estimate& est, int64_t t_ns);

  int count() const { return n_events_; }
  uint64_t dropped() const { return dropped_; }
  const DetectedPush& event(int i) const { return events_[i]; }

 private:
  std::array<DetectedPush, kMaxEvents> events_{};
  int n_events_ = 0;
  uint64_t dropped_ = 0;
  int open_ = -1;  // the event of the push in progress, updated as it is classified
};

}  // namespace poise
