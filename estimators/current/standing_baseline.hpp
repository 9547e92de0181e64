#pragma once
// The standing currents (thesis §13.2: every increment is measured over them). Learned as the
// mean of the first learn_s seconds of samples, then tracked by a slow exponential average, but
// only in cycles the caller calls quiet (no push, no fall, no slip): a push must never teach the
// baseline that it is normal. Saturated samples never enter it. relearn() replaces the learned
// values at once, when the caller has established that the robot stands somewhere new
// (PushEstimator's re-learning, docs/estimation.md "A new stance").
//
// Copy and move: plain value type.

#include <array>
#include <cstdint>

#include "drivers/io/sensor_frame.hpp"

namespace poise::est {

struct StandingBaselineConfig {
  int n = 0;                  // values tracked (channels)
  double learn_s = 0.5;       // start-up window
  double track_tau_s = 20.0;  // slow tracking afterwards
};

class StandingBaseline final {
 public:
  void init(const StandingBaselineConfig& cfg);
  // RT-safe. One sample at time t_ns. quiet: the caller's judgement that nothing is happening.
  // skip_mask: values not to use this time (saturated channels).
  void update(const std::array<double, kMaxCurrentChannels>& x, int64_t t_ns, bool quiet,
              uint32_t skip_mask);
  // RT-safe. The standing values are now x (the first n), and tracking goes on from them. Only
  // once learned: the start-up window decides first.
  void relearn(const std::array<double, kMaxCurrentChannels>& x);
  bool learned() const { return learned_; }
  const std::array<double, kMaxCurrentChannels>& mean() const { return mean_; }
  double mean(int c) const { return mean_[c]; }

 private:
  StandingBaselineConfig cfg_{};
  std::array<double, kMaxCurrentChannels> sum_{}, mean_{};
  std::array<int64_t, kMaxCurrentChannels> count_{};
  bool learned_ = false, started_ = false;
  int64_t t_start_ns_ = 0, t_last_ns_ = 0;
};

}  // namespace poise::est
