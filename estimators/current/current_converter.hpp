#pragma once
// Counts → amps for every current-sense channel, once a cycle (docs/method.md §3), with the RC
// low-pass's lag undone where asked and saturation flagged per channel.
//
// Lag: the ADC sees v with tau·dv/dt = G·R_s·I − v, so I = (v + tau·dv/dt)/(G·R_s). Taking the
// derivative of a 10-bit signal raw would amplify its noise without bound; the inverse is
// therefore a lead–lag (1 + tau·s)/(1 + tau_f·s) with a short smoothing constant tau_f, which
// moves the effective corner from 1/(2π·tau) ≈ 3.4 Hz up to 1/(2π·tau_f) at a noise gain of
// tau/tau_f. Written as tau/tau_f·v + (1 − tau/tau_f)·LP_tau_f(v) it needs one state a channel.
//
// A channel at full scale is saturated: its count is a lower bound, so the amps (both the raw and
// the lag-undone value) are marked and must not be trusted as magnitudes.
//
// Copy and move: plain value type (fixed-size arrays), copyable.

#include <array>
#include <cstdint>

#include "drivers/io/sensor_frame.hpp"
#include "estimators/current/channel_calibration.hpp"

namespace poise::est {

struct CurrentConverterConfig {
  int n_channels = 0;
  std::array<ChannelCalibration, kMaxCurrentChannels> cal{};
  bool undo_filter_lag = true;
  double lag_smoothing_s = 0.008;    // tau_f of the lead–lag inverse
  int saturation_margin_counts = 0;  // counts >= max_counts − margin are saturated
};

struct CurrentReading {
  bool fresh = false;                               // a new board sample was converted this cycle
  uint32_t saturated_mask = 0;                      // bit c: channel c at full scale in this sample
  std::array<double, kMaxCurrentChannels> raw_A{};  // counts → amps, still lagged by the RC
  std::array<double, kMaxCurrentChannels> i_A{};    // lag undone (or = raw_A when disabled)
};

class CurrentConverter final {
 public:
  // Not RT-safe in principle (may validate); allocates nothing.
  void init(const CurrentConverterConfig& cfg);
  // RT-safe. Converts in when it is a new sample (seq or time changed); otherwise leaves out as
  // it was, with fresh = false. Corrupt/missing samples are the caller's to flag.
  void step(const CurrentCounts& in, CurrentReading& out);
  const CurrentConverterConfig& config() const { return cfg_; }

 private:
  CurrentConverterConfig cfg_{};
  std::array<double, kMaxCurrentChannels> lp_V_{};  // LP_tau_f(v) per channel
  bool primed_ = false;
  int64_t last_t_ns_ = 0;
  uint32_t last_seq_ = 0;
};

}  // namespace poise::est
