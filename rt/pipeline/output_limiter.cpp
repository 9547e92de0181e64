#include "rt/pipeline/output_limiter.hpp"

#include <algorithm>
#include <cmath>

#include "rt/config_error.hpp"

namespace poise::rt {

void OutputLimiter::init(const JointLimits& limits, const std::string& source) {
  if (limits.n_joints == 0 || limits.n_joints > kMaxJoints) {
    throw ConfigError(source, "joints", "need 1.." + std::to_string(kMaxJoints) + " joints");
  }
  for (int j = 0; j < limits.n_joints; ++j) {
    const std::string field = "joint " + std::to_string(j);
    if (!(limits.q_min_rad[j] < limits.q_max_rad[j])) {
      throw ConfigError(source, field, "lower limit is not below the upper limit");
    }
    if (!(limits.v_max_radps[j] > 0) || !std::isfinite(limits.v_max_radps[j])) {
      throw ConfigError(source, field, "velocity limit must be positive and finite");
    }
  }
  limits_ = limits;
  have_prev_ = false;
}

void OutputLimiter::apply(const std::array<double, kMaxJoints>& target_rad, double dt_s,
                          JointCommand& cmd) {
  cmd.n_joints = limits_.n_joints;
  for (int j = 0; j < limits_.n_joints; ++j) {
    double q = target_rad[j];
    if (!std::isfinite(q)) {
      ++stats_.non_finite;
      q = have_prev_ ? prev_[j] : 0.5 * (limits_.q_min_rad[j] + limits_.q_max_rad[j]);
    }
    if (q < limits_.q_min_rad[j] || q > limits_.q_max_rad[j]) {
      ++stats_.position_clamps;
      q = std::clamp(q, limits_.q_min_rad[j], limits_.q_max_rad[j]);
    }
    if (have_prev_) {
      const double step = limits_.v_max_radps[j] * dt_s;
      if (q > prev_[j] + step || q < prev_[j] - step) {
        ++stats_.rate_clamps;
        q = std::clamp(q, prev_[j] - step, prev_[j] + step);
      }
    }
    cmd.q_rad[j] = q;
    prev_[j] = q;
  }
  for (int j = limits_.n_joints; j < kMaxJoints; ++j) cmd.q_rad[j] = 0;
  have_prev_ = true;
}

}  // namespace poise::rt
