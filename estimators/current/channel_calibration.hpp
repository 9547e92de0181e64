#pragma once
// One current-sense channel's calibration (docs/method.md §3): ADC count → volts → amps. The chain
// is shunt R_s → INA196 (gain G) → RC low-pass (time constant tau) → Arduino ADC (bits, V_ref).
// Every number is a per-channel calibration value, never a hidden constant: two boards, two
// shunts or a re-soldered capacitor differ, and the thesis changed its shunt mid-project.

#include <cstdint>

namespace poise::est {

struct ChannelCalibration {
  double offset_counts = 0.0;  // ADC reading at zero current (amplifier offset). Unit: [counts]
  double gain_V_per_V = 20.0;  // INA196 gain G
  double shunt_ohm = 0.08;     // R_s (the thesis fitted 0.08 Ω after 0.1 Ω saturated)
  double vref_V = 5.0;         // ADC reference
  int adc_bits = 10;
  double filter_tau_s = 0.047;             // RC low-pass before the ADC: 1 kΩ · 47 µF
  double idle_A = 0.005;                   // the servo's idle draw (no torque). Unit: [A]
  double torque_constant_Nm_per_A = 0.69;  // K (docs/method.md §2): |τ| = K · (I − I_idle)

  int max_counts() const { return (1 << adc_bits) - 1; }

  // The one mapping between this board's counts and amps: every conversion in the project goes
  // through these (the estimator's, sensor health's, the faults', the tools'), built from the
  // chain's two scales, the ADC's volts per count and the shunt and amplifier's volts per
  // ampere.
  double volts_per_count() const { return vref_V / static_cast<double>(1 << adc_bits); }
  double volts_per_A() const { return gain_V_per_V * shunt_ohm; }
  // A change of current against a change of counts (no offset): the scale alone. A change of
  // d_A amps moves the reading by counts_of_change(d_A) counts, multiplied out in the chain's
  // order (amps, then the amplifier, then the ADC), so a sum of changes is as exact as the
  // estimator has always taken it.
  double counts_of_change(double d_A) const {
    return d_A * gain_V_per_V * shunt_ohm / volts_per_count();
  }
  double counts_per_A() const { return counts_of_change(1.0); }
  double amps_per_count() const { return volts_per_count() / volts_per_A(); }
  // A reading. The ADC floors v/V_ref·2^bits, so a count c stands for the middle of its step,
  // c + 0.5, above the amplifier's offset: the volts at the ADC, and the amps they carry.
  double volts(double counts) const { return (counts + 0.5 - offset_counts) * volts_per_count(); }
  double amps_per_V() const { return 1.0 / volts_per_A(); }
  double amps(double counts) const { return volts(counts) * amps_per_V(); }
  // The (unfloored) count a steady current of i_A reads as: amps() inverted.
  double counts(double i_A) const { return i_A * counts_per_A() + offset_counts - 0.5; }
  // |τ| a current carries beyond the servo's idle draw, never negative. Unit: [N·m]
  double torque_Nm(double i_A) const {
    const double e = i_A - idle_A;
    return e > 0.0 ? torque_constant_Nm_per_A * e : 0.0;
  }
};

}  // namespace poise::est
