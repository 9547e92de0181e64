#pragma once
// One current-sense channel from shunt to ADC count (docs/method.md §3, thesis §12): shunt R_s,
// INA196 (gain G) whose output is a PWM-shaped pulse train that tracks the servo's drive, an RC
// low-pass before the Arduino, and a 10-bit ADC at a 5 V reference with noise, quantisation
// and saturation at full scale.
//
// The amplifier output: pulses at the servo's PWM frequency whose mean is G·R_s·I. The duty
// grows with the current (I / full_duty_A, at least min_duty) and the pulse height is what
// makes the mean right, clipped at the amplifier's output swing. So small currents are thin
// pulses, large ones wide pulses, as the thesis saw on the scope (Figs. 12.2-12.4). The RC
// filter integrates that train exactly (piecewise exponentials), so its ripple and its lag are
// both in the counts.

#include <cstdint>

#include "drivers/sim/sim_rng.hpp"

namespace poise::sim {

struct SensingChainParams {
  double shunt_ohm = 0.08;
  double gain_V_per_V = 20.0;
  double filter_R_ohm = 1000.0;
  double filter_C_F = 47e-6;
  double adc_vref_V = 5.0;
  int adc_bits = 10;
  double adc_noise_V = 0.0024;  // white noise at the ADC input, one sigma (~0.5 count)
  double pwm_hz = 2000.0;       // servo drive PWM seen at the amplifier output
  double full_duty_A = 3.1;     // current at which the pulse train becomes DC
  double min_duty = 0.02;
  double amp_vmax_V = 5.0;  // amplifier output swing
  // Conversions per frame. 1: the thesis's Arduino, one conversion when asked. K > 1: an
  // oversampling board (docs/estimation.md, "A faster board") converts K times, evenly spread
  // over each frame, and sends their sum (10-bit conversions → a K·1023 full scale). Averaging
  // over whole PWM periods takes the ripple out, which a fast RC alone lets through, and the
  // K conversions' independent noise averages down by √K.
  int adc_oversample = 1;

  double filter_tau_s() const { return filter_R_ohm * filter_C_F; }
  int adc_max_counts() const { return (1 << adc_bits) - 1; }
};

// Per-channel state.
struct SensingChainState {
  double v_filter_V = 0.0;    // voltage on the filter capacitor (the ADC input)
  double pwm_phase_s = 0.0;   // time since the start of the current PWM period
  uint32_t frame_counts = 0;  // adc_oversample > 1: the last frame's sum of conversions
};

// RT-safe. Advances the filter by dt_s with a constant mean supply current i_A.
void sensing_chain_advance(const SensingChainParams& p, SensingChainState& s, double i_A,
                           double dt_s);

// RT-safe. The filter's steady state for a constant current (the ideal DC reading). Unit: [V].
inline double sensing_chain_dc_V(const SensingChainParams& p, double i_A) {
  const double v = p.gain_V_per_V * p.shunt_ohm * i_A;
  return v < p.amp_vmax_V ? v : p.amp_vmax_V;
}

// RT-safe. The Arduino's conversion of voltage v_V plus noise_V: floor(v / vref * 2^bits),
// clamped to [0, 2^bits - 1].
uint16_t adc_counts(const SensingChainParams& p, double v_V, double noise_V);

// RT-safe. An oversampling board's frame: advances the filter by frame_s in adc_oversample
// equal steps with a constant mean supply current i_A, converts after each step (noise from
// rng) and returns the sum of the conversions.
// offset_V is the amplifier's output offset, added at the ADC input.
uint32_t sensing_chain_frame(const SensingChainParams& p, SensingChainState& s, double i_A,
                             double frame_s, double offset_V, SimRng& rng);

}  // namespace poise::sim
