#include <gtest/gtest.h>

#include <cmath>

#include "estimators/current/current_converter.hpp"
#include "rt/alloc_counter.hpp"

namespace poise::est {
namespace {

CurrentCounts counts_frame(int n, uint16_t value, int64_t t_ns, uint32_t seq) {
  CurrentCounts c;
  c.n_channels = static_cast<uint16_t>(n);
  c.t_rx_ns = t_ns;
  c.seq = seq;
  c.flags = 0;
  for (int i = 0; i < n; ++i) c.counts[i] = value;
  return c;
}

CurrentConverterConfig plain_config(int n) {
  CurrentConverterConfig cfg;
  cfg.n_channels = n;
  cfg.undo_filter_lag = false;
  return cfg;
}

TEST(CurrentConverter, converts_counts_to_amps_with_the_spec_chain) {
  CurrentConverter conv;
  conv.init(plain_config(2));
  CurrentReading r;
  conv.step(counts_frame(2, 328, 1'000'000, 1), r);
  ASSERT_TRUE(r.fresh);
  // 5 V / 1024 per count over 20 V/V · 0.08 Ω = 3.05 mA a count (docs/method.md §3).
  EXPECT_NEAR(r.raw_A[0], 328.5 * 5.0 / 1024.0 / 1.6, 1e-12);
  EXPECT_NEAR(r.raw_A[0], 1.0, 0.003);
  EXPECT_EQ(r.raw_A[0], r.i_A[0]);
}

TEST(CurrentConverter, applies_each_channels_own_offset_gain_shunt_and_reference) {
  CurrentConverterConfig cfg = plain_config(2);
  cfg.cal[1].offset_counts = 10.0;
  cfg.cal[1].shunt_ohm = 0.1;
  cfg.cal[1].gain_V_per_V = 50.0;
  cfg.cal[1].vref_V = 3.3;
  CurrentConverter conv;
  conv.init(cfg);
  CurrentReading r;
  conv.step(counts_frame(2, 500, 1, 1), r);
  EXPECT_NEAR(r.raw_A[1], (500.5 - 10.0) * 3.3 / 1024.0 / 5.0, 1e-12);
  EXPECT_NEAR(r.raw_A[0], 500.5 * 5.0 / 1024.0 / 1.6, 1e-12);
}

TEST(CurrentConverter, flags_saturation_per_channel_per_sample) {
  CurrentConverter conv;
  conv.init(plain_config(3));
  CurrentReading r;
  CurrentCounts c = counts_frame(3, 100, 1, 1);
  c.counts[1] = 1023;
  conv.step(c, r);
  EXPECT_EQ(r.saturated_mask, 0b010u);
  c = counts_frame(3, 100, 2, 2);
  conv.step(c, r);
  EXPECT_EQ(r.saturated_mask, 0u);
}

TEST(CurrentConverter, does_not_reconvert_a_sample_it_has_seen) {
  CurrentConverter conv;
  conv.init(plain_config(1));
  CurrentReading r;
  conv.step(counts_frame(1, 100, 5, 7), r);
  EXPECT_TRUE(r.fresh);
  conv.step(counts_frame(1, 100, 5, 7), r);
  EXPECT_FALSE(r.fresh);
  CurrentCounts missing = counts_frame(1, 100, 6, 8);
  missing.flags = kSampleMissing;
  conv.step(missing, r);
  EXPECT_FALSE(r.fresh);
}

// The RC filter's response to a current step, sampled at 1 kHz and quantised like the ADC.
TEST(CurrentConverter, undoing_the_rc_lag_sees_a_step_several_times_sooner) {
  const double tau = 0.047, dt = 0.001, i_step = 1.5;
  CurrentConverterConfig cfg;
  cfg.n_channels = 1;
  cfg.undo_filter_lag = true;
  cfg.lag_smoothing_s = 0.008;
  CurrentConverter conv;
  conv.init(cfg);
  const ChannelCalibration cal;
  double v = cal.gain_V_per_V * cal.shunt_ohm * 0.2;  // steady at 0.2 A
  const double u = cal.gain_V_per_V * cal.shunt_ohm * i_step;
  CurrentReading r;
  int t90_raw = -1, t90_undone = -1;
  const double target = 0.2 + 0.9 * (i_step - 0.2);
  for (int k = -50; k < 400; ++k) {
    if (k >= 0) v = u + (v - u) * std::exp(-dt / tau);
    const auto counts = static_cast<uint16_t>(std::floor(v / cal.volts_per_count()));
    conv.step(counts_frame(1, counts, (k + 100) * 1'000'000LL, static_cast<uint32_t>(k + 100)), r);
    if (k >= 0 && t90_raw < 0 && r.raw_A[0] >= target) t90_raw = k;
    if (k >= 0 && t90_undone < 0 && r.i_A[0] >= target) t90_undone = k;
  }
  // 90 % of a step takes 2.3 tau = 108 ms through the RC alone; with tau_f = 8 ms, ~18 ms.
  EXPECT_NEAR(t90_raw, 108, 3);
  EXPECT_LE(t90_undone, 25);
  EXPECT_NEAR(r.i_A[0], i_step, 0.01);  // and no bias once settled
}

TEST(CurrentConverter, step_allocates_nothing) {
  ASSERT_TRUE(rt::alloc_counting_active());
  CurrentConverterConfig cfg;
  cfg.n_channels = 11;
  CurrentConverter conv;
  conv.init(cfg);
  CurrentReading r;
  rt::AllocScope scope;
  for (int k = 0; k < 1000; ++k)
    conv.step(counts_frame(11, static_cast<uint16_t>(100 + k % 7), k * 1'000'000LL,
                           static_cast<uint32_t>(k)),
              r);
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(ChannelCalibration, torque_is_k_times_current_beyond_idle_and_never_negative) {
  ChannelCalibration cal;
  EXPECT_NEAR(cal.torque_Nm(1.005), 0.69, 1e-12);
  EXPECT_EQ(cal.torque_Nm(0.001), 0.0);
}

}  // namespace
}  // namespace poise::est
