#include "estimators/current/standing_baseline.hpp"

#include <cmath>

namespace poise::est {

void StandingBaseline::init(const StandingBaselineConfig& cfg) {
  cfg_ = cfg;
  sum_.fill(0.0);
  mean_.fill(0.0);
  count_.fill(0);
  learned_ = started_ = false;
  t_start_ns_ = t_last_ns_ = 0;
}

void StandingBaseline::update(const std::array<double, kMaxCurrentChannels>& x, int64_t t_ns,
                              bool quiet, uint32_t skip_mask) {
  if (!started_) {
    started_ = true;
    t_start_ns_ = t_last_ns_ = t_ns;
  }
  if (!learned_) {
    // During learning everything counts but saturation: the robot is assumed to be standing
    // still at start-up, which is what poised's start-up sequence guarantees.
    for (int c = 0; c < cfg_.n; ++c) {
      if ((skip_mask >> c) & 1u) continue;
      sum_[c] += x[c];
      ++count_[c];
      mean_[c] = sum_[c] / static_cast<double>(count_[c]);
    }
    if (static_cast<double>(t_ns - t_start_ns_) * 1e-9 >= cfg_.learn_s) {
      learned_ = true;
      for (int c = 0; c < cfg_.n; ++c) learned_ = learned_ && count_[c] > 0;
    }
    t_last_ns_ = t_ns;
    return;
  }
  const double dt_s = static_cast<double>(t_ns - t_last_ns_) * 1e-9;
  t_last_ns_ = t_ns;
  if (!quiet || dt_s <= 0.0) return;
  const double a = 1.0 - std::exp(-dt_s / cfg_.track_tau_s);
  for (int c = 0; c < cfg_.n; ++c) {
    if ((skip_mask >> c) & 1u) continue;
    mean_[c] += a * (x[c] - mean_[c]);
  }
}

void StandingBaseline::relearn(const std::array<double, kMaxCurrentChannels>& x) {
  if (!learned_) return;
  for (int c = 0; c < cfg_.n; ++c) mean_[c] = x[c];
}

}  // namespace poise::est
