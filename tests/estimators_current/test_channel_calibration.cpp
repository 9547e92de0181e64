// ChannelCalibration: the one mapping between a board's counts and amps. Every form it offers
// is the same mapping, for the thesis board (10 bits) and the fast board (16 summed 10-bit
// conversions, 14 bits), with a channel's own offset, gain, shunt and reference.
#include <gtest/gtest.h>

#include "estimators/current/channel_calibration.hpp"

namespace poise::est {
namespace {

ChannelCalibration thesis() { return ChannelCalibration{}; }
ChannelCalibration fast() {
  ChannelCalibration c;
  c.adc_bits = 14;  // 16 conversions of 5 V / 1024 summed: 5 V / 16384 a count
  return c;
}
ChannelCalibration odd() {
  ChannelCalibration c;
  c.offset_counts = 11.37;
  c.gain_V_per_V = 50.0;
  c.shunt_ohm = 0.1;
  c.vref_V = 3.3;
  c.adc_bits = 12;
  return c;
}

TEST(ChannelCalibration, counts_per_ampere_are_the_chains_scales) {
  // 20 V/V · 0.08 Ω over 5 V / 1024: 327.68 counts an ampere, 3.05 mA a count.
  EXPECT_NEAR(thesis().counts_per_A(), 327.68, 1e-9);
  EXPECT_NEAR(thesis().amps_per_count(), 1.0 / 327.68, 1e-15);
  EXPECT_NEAR(fast().counts_per_A(), 16 * 327.68, 1e-8);
  EXPECT_NEAR(odd().counts_per_A(), 5.0 / (3.3 / 4096.0), 1e-9);
}

TEST(ChannelCalibration, every_form_is_the_same_mapping) {
  for (const ChannelCalibration& c : {thesis(), fast(), odd()}) {
    EXPECT_EQ(c.counts_per_A(), c.counts_of_change(1.0));
    EXPECT_NEAR(c.counts_per_A() * c.amps_per_count(), 1.0, 1e-15);
    EXPECT_NEAR(c.amps_per_V() * c.volts_per_A(), 1.0, 1e-15);
    for (double n : {0.0, 1.0, 37.0, 500.0, 1023.0}) {
      // A count stands for the middle of its step, above the offset.
      EXPECT_NEAR(c.amps(n), (n + 0.5 - c.offset_counts) * c.amps_per_count(), 1e-12);
      EXPECT_NEAR(c.volts(n), c.amps(n) * c.volts_per_A(), 1e-12);
      EXPECT_NEAR(c.counts(c.amps(n)), n, 1e-9);  // counts() inverts amps()
      // A change of counts between two readings is the change of amps times counts per A.
      EXPECT_NEAR(c.counts_of_change(c.amps(n) - c.amps(0.0)), n, 1e-9);
    }
  }
}

}  // namespace
}  // namespace poise::est
