#include "drivers/sim/sensing_chain.hpp"

#include <algorithm>
#include <cmath>

namespace poise::sim {

void sensing_chain_advance(const SensingChainParams& p, SensingChainState& s, double i_A,
                           double dt_s) {
  const double tau_s = p.filter_tau_s();
  const double period_s = 1.0 / p.pwm_hz;
  const double i_pos_A = std::max(0.0, i_A);
  const double duty = std::clamp(i_pos_A / p.full_duty_A, p.min_duty, 1.0);
  const double v_mean_V = p.gain_V_per_V * p.shunt_ohm * i_pos_A;
  const double v_high_V = std::min(v_mean_V / duty, p.amp_vmax_V);
  const double t_on_s = duty * period_s;

  double v = s.v_filter_V;
  double phase = s.pwm_phase_s;
  double left = dt_s;
  // Whole periods in closed form: one period maps v -> A v + B, so n periods give
  // A^n v + B (1 - A^n) / (1 - A). That keeps the cost bounded whatever pwm_hz is.
  while (left > 0.0) {
    if (phase == 0.0 && left >= period_s) {
      const double n = std::floor(left / period_s);
      const double a_on = std::exp(-t_on_s / tau_s);
      const double a_off = std::exp(-(period_s - t_on_s) / tau_s);
      const double a = a_on * a_off;
      const double b = v_high_V * (1.0 - a_on) * a_off;
      const double an = std::exp(-n * period_s / tau_s);
      v = an * v + b * (1.0 - an) / (1.0 - a);
      left -= n * period_s;
      continue;
    }
    const bool on = phase < t_on_s;
    const double edge = on ? t_on_s : period_s;
    const double seg = std::min(left, edge - phase);
    const double target = on ? v_high_V : 0.0;
    v = target + (v - target) * std::exp(-seg / tau_s);
    phase += seg;
    left -= seg;
    if (phase >= period_s - 1e-15) phase = 0.0;
  }
  s.v_filter_V = v;
  s.pwm_phase_s = phase;
}

uint32_t sensing_chain_frame(const SensingChainParams& p, SensingChainState& s, double i_A,
                             double frame_s, double offset_V, SimRng& rng) {
  const int k_n = std::max(1, p.adc_oversample);
  const double step_s = frame_s / k_n;
  uint32_t sum = 0;
  for (int k = 0; k < k_n; ++k) {
    sensing_chain_advance(p, s, i_A, step_s);
    sum += adc_counts(p, s.v_filter_V + offset_V, p.adc_noise_V * rng.gaussian());
  }
  return sum;
}

uint16_t adc_counts(const SensingChainParams& p, double v_V, double noise_V) {
  const double full = static_cast<double>(1 << p.adc_bits);
  const double c = std::floor((v_V + noise_V) / p.adc_vref_V * full);
  return static_cast<uint16_t>(std::clamp(c, 0.0, full - 1.0));
}

}  // namespace poise::sim
