#include "rt/pipeline/pipeline.hpp"

#include "rt/config_error.hpp"

namespace poise::rt {

void Pipeline::init(const PipelineConfig& config, RobotIo& io, EstimatorStage& estimator,
                    PolicyStage& policy, const std::string& source) {
  if (!(config.rate_hz >= kMinRateHz && config.rate_hz <= kMaxRateHz)) {
    throw ConfigError(source, "rate_hz", "must be within 50..2000 Hz");
  }
  limiter_.init(config.limits, source);
  for (int j = 0; j < config.limits.n_joints; ++j) {
    if (config.safe_stance_rad[j] < config.limits.q_min_rad[j] ||
        config.safe_stance_rad[j] > config.limits.q_max_rad[j]) {
      throw ConfigError(source, "safe stance, joint " + std::to_string(j),
                        "outside the joint's limits");
    }
  }
  config_ = config;
  io_ = &io;
  estimator_ = &estimator;
  policy_ = &policy;
  safety_.init(config.safety);
  health_.init(config.health, config.channels);
  dt_s_ = 1.0 / config.rate_hz;
  // Until the first cycle, the servos are taken to hold the safe stance.
  last_cmd_.n_joints = config.limits.n_joints;
  last_cmd_.q_rad = config.safe_stance_rad;
}

void Pipeline::step(const CycleInfo& cycle, bool overran, CycleRecord& out) {
  out.cycle = cycle.index;
  out.t_ns = cycle.deadline_ns;
  // Loop time, not wall time: a replay sees the same times as the run it replays.
  const int64_t t = cycle.deadline_ns;

  io_->read(t, out.in);
  if (out.in.fault != kDriverFaultNone) {
    if (driver_faults_ == 0) first_fault_ns_ = t;
    driver_faults_ |= out.in.fault;
  }
  // The record keeps what the driver read; the estimator and the policy see it checked.
  out.health = health_.step(out.in, t, checked_);
  estimator_->step(checked_, last_cmd_, t, out.est);
  policy_->step(out.est, checked_, t, out.pol);

  out.safe_reasons = safety_.step(t, out.est, out.pol, overran, out.in.fault != 0, out.health);
  const auto& target = out.safe_reasons ? config_.safe_stance_rad : out.pol.q_target_rad;
  limiter_.apply(target, dt_s_, out.cmd);
  out.cmd.t_ns = t;
  io_->write(t, out.cmd);
  last_cmd_ = out.cmd;

  // A push is logged at its onset; region, class and size follow once the estimator has
  // decided them (a window after the onset), and a push it withdraws (a foot slip, or no
  // larger than the onset threshold) stays in the log, marked.
  if (out.est.push_onset) {
    open_event_ = -1;
    if (n_events_ < kMaxEvents) {
      open_event_ = n_events_++;
      DetectedPush& e = events_[open_event_];
      e = DetectedPush{};
      e.t_ns = out.est.push_onset_ns ? out.est.push_onset_ns : t;
    } else {
      ++events_dropped_;
    }
  }
  if (open_event_ >= 0) {
    DetectedPush& e = events_[open_event_];
    if (out.est.flags & kEstFootSlip) e.foot_slip = true;
    if (out.est.flags & kEstWithdrawn) e.withdrawn = true;
    // Only while the push is active: on the cycle it ends, the estimate still carries the held
    // region but its direction is the instantaneous one again (about zero by then).
    if (out.est.push_active && out.est.region != PushRegion::kNone) {
      e.classified = true;
      e.region = out.est.region;
      e.magnitude = out.est.magnitude;
      e.sagittal_dir = out.est.sagittal_dir;
      e.coronal_dir = out.est.coronal_dir;
      e.push_Nm = out.est.push_Nm;
    }
    if (!out.est.push_active && !out.est.push_onset) open_event_ = -1;
  }
}

}  // namespace poise::rt
