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
  // The model's torque per joint is the estimator's of the cycle before (it runs after).
  out.health = health_.step(out.in, std::span<const double>(tau_model_Nm_.data(), n_tau_model_),
                            t, checked_);
  estimator_->step(checked_, last_cmd_, t, out.est);
  n_tau_model_ = out.est.n_joints;
  tau_model_Nm_ = out.est.tau_gravity_Nm;
  policy_->step(out.est, checked_, t, out.pol);

  out.safe_reasons = safety_.step(t, out.est, out.pol, overran, out.in.fault != 0, out.health);
  const auto& target = out.safe_reasons ? config_.safe_stance_rad : out.pol.q_target_rad;
  limiter_.apply(target, dt_s_, out.cmd);
  out.cmd.t_ns = t;
  io_->write(t, out.cmd);
  last_cmd_ = out.cmd;
}

}  // namespace poise::rt
