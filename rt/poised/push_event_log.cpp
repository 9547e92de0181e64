#include "rt/poised/push_event_log.hpp"

namespace poise {

// A push is logged at its onset; region, class and size follow once the estimator has decided
// them (a window after the onset), and a push it withdraws (a foot slip, or no larger than the
// onset threshold) stays in the log, marked.
void PushEventLog::record(const Estimate& est, int64_t t_ns) {
  if (est.push_onset) {
    open_ = -1;
    if (n_events_ < kMaxEvents) {
      open_ = n_events_++;
      DetectedPush& e = events_[open_];
      e = DetectedPush{};
      e.t_ns = est.push_onset_ns ? est.push_onset_ns : t_ns;
    } else {
      ++dropped_;
    }
  }
  if (open_ < 0) return;
  DetectedPush& e = events_[open_];
  if (est.flags & kEstFootSlip) e.foot_slip = true;
  if (est.flags & kEstWithdrawn) e.withdrawn = true;
  // Only while the push is active: on the cycle it ends, the estimate still carries the held
  // region but its direction is the instantaneous one again (about zero by then).
  if (est.push_active && est.region != PushRegion::kNone) {
    e.classified = true;
    e.region = est.region;
    e.magnitude = est.magnitude;
    e.sagittal_dir = est.sagittal_dir;
    e.coronal_dir = est.coronal_dir;
    e.push_Nm = est.push_Nm;
  }
  if (!est.push_active && !est.push_onset) open_ = -1;
}

}  // namespace poise
