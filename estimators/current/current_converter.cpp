#include "estimators/current/current_converter.hpp"

#include <cmath>

namespace poise::est {

void CurrentConverter::init(const CurrentConverterConfig& cfg) {
  cfg_ = cfg;
  lp_V_.fill(0.0);
  primed_ = false;
  last_t_ns_ = 0;
  last_seq_ = 0;
}

void CurrentConverter::step(const CurrentCounts& in, CurrentReading& out) {
  out.fresh = false;
  if ((in.flags & kSampleMissing) != 0) return;
  if (primed_ && in.t_rx_ns == last_t_ns_ && in.seq == last_seq_) return;
  const double dt_s = primed_ ? static_cast<double>(in.t_rx_ns - last_t_ns_) * 1e-9 : 0.0;
  out.fresh = true;
  out.saturated_mask = 0;
  const int n = cfg_.n_channels < in.n_channels ? cfg_.n_channels : in.n_channels;
  for (int c = 0; c < n; ++c) {
    const ChannelCalibration& cal = cfg_.cal[c];
    const double counts = in.counts[c];
    if (counts >= cal.max_counts() - cfg_.saturation_margin_counts) out.saturated_mask |= 1u << c;
    // The lag is undone in volts, at the ADC, where the RC acts; both outputs are amps through
    // the calibration's one mapping (raw_A is cal.amps(counts)).
    const double v_V = cal.volts(counts);
    const double a_per_V = cal.amps_per_V();
    out.raw_A[c] = cal.amps(counts);
    if (!cfg_.undo_filter_lag || cal.filter_tau_s <= 0.0) {
      out.i_A[c] = out.raw_A[c];
      continue;
    }
    const double tf = cfg_.lag_smoothing_s;
    if (!primed_ || dt_s <= 0.0) {
      lp_V_[c] = v_V;  // start in steady state: no fake transient at the first sample
    } else {
      lp_V_[c] += (1.0 - std::exp(-dt_s / tf)) * (v_V - lp_V_[c]);
    }
    const double r = cal.filter_tau_s / tf;
    out.i_A[c] = (r * v_V + (1.0 - r) * lp_V_[c]) * a_per_V;
  }
  primed_ = true;
  last_t_ns_ = in.t_rx_ns;
  last_seq_ = in.seq;
}

}  // namespace poise::est
