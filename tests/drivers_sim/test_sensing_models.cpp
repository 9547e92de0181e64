// The servo, supply-current, sensing-chain and IMU models on their own (no physics).
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/imu_model.hpp"
#include "drivers/sim/rs1270_servo.hpp"
#include "drivers/sim/sensing_chain.hpp"
#include "drivers/sim/supply_current.hpp"

namespace poise::sim {
namespace {

Rs1270Params no_play() {
  Rs1270Params p;
  p.backlash_rad = 0.0;
  p.gear_friction_Nm = 0.0;
  return p;
}

TEST(Rs1270Servo, no_drive_inside_the_deadband_and_full_stall_torque_beyond_the_band) {
  const Rs1270Params p = no_play();
  Rs1270State s;
  const double db_rad = p.deadband_us / p.us_per_rad;
  EXPECT_DOUBLE_EQ(rs1270_step(p, s, 1500.0, 0.9 * db_rad, 0.0, 1e-3), 0.0);
  EXPECT_DOUBLE_EQ(rs1270_step(p, s, 1500.0, -0.9 * db_rad, 0.0, 1e-3), 0.0);
  // 0.5 rad of error is far beyond the 0.1 rad band: the torque saturates at stall.
  EXPECT_DOUBLE_EQ(rs1270_step(p, s, 1500.0 + 0.5 * p.us_per_rad, 0.0, 0.0, 1e-3), 3.43);
  EXPECT_DOUBLE_EQ(rs1270_step(p, s, 1500.0 - 0.5 * p.us_per_rad, 0.0, 0.0, 1e-3), -3.43);
  // Proportional in between, continuous at the band's edge.
  const double e = 0.05;
  EXPECT_NEAR(rs1270_step(p, s, 1500.0 + e * p.us_per_rad, 0.0, 0.0, 1e-3),
              3.43 * (e - db_rad) / p.full_duty_error_rad, 1e-9);
}

TEST(Rs1270Servo, free_shaft_never_exceeds_the_noload_speed) {
  Rs1270Params p = no_play();
  Rs1270State s;
  const double inertia_kgm2 = 0.002;
  double theta = 0.0, omega = 0.0, peak = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 2 s towards a target 1.5 rad away
    const double tau = rs1270_step(p, s, 1500.0 + 1.5 * p.us_per_rad, theta, omega, 1e-3);
    omega += tau / inertia_kgm2 * 1e-3;
    theta += omega * 1e-3;
    peak = std::max(peak, omega);
  }
  EXPECT_LE(peak, 9.5);
  EXPECT_GT(peak, 8.0);  // and it does get close: 60 degrees in ~0.11 s
  EXPECT_NEAR(theta, 1.5, 0.02);
}

TEST(Rs1270Servo, backlash_delivers_no_torque_until_the_play_is_crossed) {
  Rs1270Params p;
  p.gear_friction_Nm = 0.0;
  Rs1270State s;
  s.gap_rad = 0.5 * p.backlash_rad;  // engaged on the positive side
  EXPECT_GT(rs1270_step(p, s, 1500.0 + 0.05 * p.us_per_rad, 0.0, 0.0, 1e-3), 0.0);
  // Reverse the command: the motor must first cross the whole play.
  int steps_without_torque = 0;
  for (int k = 0; k < 100; ++k) {
    const double tau = rs1270_step(p, s, 1500.0 - 0.05 * p.us_per_rad, 0.0, 0.0, 1e-3);
    if (tau != 0.0) break;
    ++steps_without_torque;
  }
  EXPECT_GE(steps_without_torque, 1);
  EXPECT_LT(steps_without_torque, 100);
  EXPECT_TRUE(s.engaged);
  EXPECT_NEAR(s.gap_rad, -0.5 * p.backlash_rad, 1e-12);
}

TEST(Rs1270Servo, motor_draws_current_while_it_crosses_the_play) {
  // The pot is on the output: an error drives the motor at once, and with the teeth apart its
  // torque accelerates the rotor, which takes current although nothing reaches the output.
  Rs1270Params p;
  p.gear_friction_Nm = 0.0;
  Rs1270State s;
  s.gap_rad = 0.5 * p.backlash_rad;
  rs1270_step(p, s, 1500.0 + 0.05 * p.us_per_rad, 0.0, 0.0, 1e-4);
  ASSERT_TRUE(s.engaged);
  const double out = rs1270_step(p, s, 1500.0 - 0.05 * p.us_per_rad, 0.0, 0.0, 1e-4);
  EXPECT_FALSE(s.engaged);
  EXPECT_EQ(out, 0.0);
  EXPECT_LT(s.motor_torque_Nm, -0.5);  // about stall·duty at first: the rotor starts from rest
  EXPECT_LT(s.motor_speed_radps, 0.0);
  // A massless rotor (the old model) would draw nothing beyond the no-load current.
  Rs1270Params massless = p;
  massless.rotor_inertia_kgm2 = 0.0;
  Rs1270State m;
  m.gap_rad = 0.5 * p.backlash_rad;
  rs1270_step(massless, m, 1500.0 + 0.05 * p.us_per_rad, 0.0, 0.0, 1e-4);
  rs1270_step(massless, m, 1500.0 - 0.05 * p.us_per_rad, 0.0, 0.0, 1e-4);
  EXPECT_EQ(m.motor_torque_Nm, 0.0);
}

TEST(SupplyCurrent, is_idle_plus_torque_over_k_whatever_the_sign) {
  const SupplyCurrentParams p;
  EXPECT_DOUBLE_EQ(supply_current_A(p, 0.0, 0.0), 0.005);
  EXPECT_NEAR(supply_current_A(p, 1.38, 0.0), 0.005 + 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(supply_current_A(p, -1.38, 0.0), supply_current_A(p, 1.38, 0.0));
  EXPECT_NEAR(supply_current_A(p, 0.0, 5.0), 0.150, 1e-12);  // turning, unloaded
}

TEST(SensingChain, dc_reading_is_gain_times_shunt_times_current) {
  const SensingChainParams p;
  for (double i_A : {0.1, 0.5, 1.0, 2.0, 3.0}) {
    SensingChainState s;
    for (int k = 0; k < 1000; ++k) sensing_chain_advance(p, s, i_A, 1e-3);  // 21 tau
    // The PWM ripple at 2 kHz through 47 ms is a few mV: the mean must be within 10 mV.
    double v_mean = 0.0;
    for (int k = 0; k < 100; ++k) {
      sensing_chain_advance(p, s, i_A, 1e-4);
      v_mean += s.v_filter_V / 100.0;
    }
    EXPECT_NEAR(v_mean, 1.6 * i_A, 0.01) << i_A;
    EXPECT_NEAR(adc_counts(p, v_mean, 0.0), std::floor(1.6 * i_A / 5.0 * 1024.0), 2.0) << i_A;
  }
}

TEST(SensingChain, rc_filter_reaches_63_percent_after_one_time_constant) {
  const SensingChainParams p;
  SensingChainState s;
  for (int k = 0; k < 47; ++k) sensing_chain_advance(p, s, 1.0, 1e-3);
  EXPECT_NEAR(s.v_filter_V / 1.6, 1.0 - std::exp(-1.0), 0.01);
  // A 10 ms spike of 3 A moves the ADC input by only a fifth of its DC value.
  SensingChainState spike;
  for (int k = 0; k < 10; ++k) sensing_chain_advance(p, spike, 3.0, 1e-3);
  EXPECT_LT(spike.v_filter_V, 0.2 * 4.8 + 0.05);
}

TEST(SensingChain, output_is_pwm_shaped_so_the_filter_ripples) {
  SensingChainParams p;
  p.pwm_hz = 200.0;  // slow PWM: ripple large enough to see
  SensingChainState s;
  for (int k = 0; k < 1000; ++k) sensing_chain_advance(p, s, 1.0, 1e-3);
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 100; ++k) {
    sensing_chain_advance(p, s, 1.0, 1e-4);
    lo = std::min(lo, s.v_filter_V);
    hi = std::max(hi, s.v_filter_V);
  }
  EXPECT_GT(hi - lo, 0.02);
  EXPECT_NEAR(0.5 * (hi + lo), 1.6, 0.05);
}

// A fast board (RC 1 ms) lets the 2 kHz PWM through: one conversion a millisecond lands at a
// fixed phase of the ripple and reads tens of counts off, by how much depending on the phase.
// Oversampling 16 conversions over the 1 ms frame (two whole PWM periods) and summing them
// reads the mean whatever the phase, with the noise averaged down by √16.
TEST(SensingChain, an_oversampling_board_cancels_the_pwm_ripple_a_fast_rc_lets_through) {
  SensingChainParams p;
  p.filter_C_F = 1e-6;      // 1 kΩ · 1 µF
  const double i_A = 0.27;  // a standing ankle servo: thin pulses, duty 0.087
  const double dc_counts = 1.6 * i_A / 5.0 * 1024.0;
  double worst_single = 0;
  for (double phase : {0.0, 0.1, 0.2, 0.3, 0.4}) {
    SensingChainState s;
    s.pwm_phase_s = phase / p.pwm_hz;
    for (int k = 0; k < 50; ++k) sensing_chain_advance(p, s, i_A, 1e-3);  // 50 tau
    worst_single = std::max(worst_single, std::abs(adc_counts(p, s.v_filter_V, 0.0) - dc_counts));
    SensingChainParams q = p;
    q.adc_oversample = 16;
    q.adc_noise_V = 0.0;
    SimRng rng(3);
    const double mean = sensing_chain_frame(q, s, i_A, 1e-3, 0.0, rng) / 16.0;
    EXPECT_NEAR(mean, dc_counts - 0.5, 1.0) << phase;  // floor: half a count low on average
  }
  EXPECT_GT(worst_single, 10.0);
  // Noise: 0.5 count per conversion, 1/4 of it per frame mean.
  SensingChainParams q = p;
  q.adc_oversample = 16;
  SensingChainState s;
  for (int k = 0; k < 50; ++k) sensing_chain_advance(q, s, i_A, 1e-3);
  SimRng rng(5);
  double sum = 0, sum2 = 0;
  constexpr int kFrames = 4000;
  for (int k = 0; k < kFrames; ++k) {
    const double m = sensing_chain_frame(q, s, i_A, 1e-3, 0.0, rng) / 16.0;
    sum += m;
    sum2 += m * m;
  }
  const double sd = std::sqrt(sum2 / kFrames - (sum / kFrames) * (sum / kFrames));
  EXPECT_GT(sd, 0.08);
  EXPECT_LT(sd, 0.2);
}

TEST(SensingChain, adc_quantises_and_saturates_at_1023) {
  const SensingChainParams p;
  EXPECT_EQ(adc_counts(p, 0.0, 0.0), 0);
  EXPECT_EQ(adc_counts(p, -0.3, 0.0), 0);
  EXPECT_EQ(adc_counts(p, 2.5, 0.0), 512);
  EXPECT_EQ(adc_counts(p, 2.5 + 0.004, 0.0), 512);  // less than one 4.88 mV step
  EXPECT_EQ(adc_counts(p, 2.5 + 0.005, 0.0), 513);
  EXPECT_EQ(adc_counts(p, 5.0, 0.0), 1023);
  EXPECT_EQ(adc_counts(p, 7.0, 0.0), 1023);
  // 4 A is beyond full scale (~3.1 A): the filtered reading pins at 1023.
  SensingChainParams hot = p;
  hot.amp_vmax_V = 7.2;  // an amplifier powered from the 7.4 V pack
  SensingChainState s;
  for (int k = 0; k < 1000; ++k) sensing_chain_advance(hot, s, 4.0, 1e-3);
  EXPECT_EQ(adc_counts(hot, s.v_filter_V, 0.0), 1023);
}

TEST(ImuModel, reads_gravity_at_rest_with_noise_bias_and_lsb) {
  ImuParams p;
  SimRng rng(7);
  ImuModel imu;
  imu.init(p, rng);
  std::array<double, 3> g{}, a{};
  double az_mean = 0.0;
  for (int k = 0; k < 1000; ++k) {
    imu.advance({0.0, 0.0, 0.0}, {0.0, 0.0, 9.81}, 1e-3);
    imu.sample(rng, g, a);
    az_mean += a[2] / 1000.0;
    // Every reading is a whole number of LSBs.
    EXPECT_NEAR(std::remainder(a[2], p.accel.lsb), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(g[0], p.gyro.lsb), 0.0, 1e-9);
  }
  EXPECT_NEAR(az_mean, 9.81, 0.8);  // within bias + scale error
  EXPECT_LT(std::abs(g[1]), 0.05);  // no rotation: bias and noise only
}

TEST(ImuModel, clips_at_range) {
  ImuParams p;
  SimRng rng(1);
  ImuModel imu;
  imu.init(p, rng);
  std::array<double, 3> g{}, a{};
  for (int k = 0; k < 200; ++k) imu.advance({100.0, 0.0, 0.0}, {0.0, 0.0, 500.0}, 1e-3);
  imu.sample(rng, g, a);
  EXPECT_LE(g[0], p.gyro.range + 1e-9);
  EXPECT_GT(g[0], p.gyro.range - 0.01);
  EXPECT_LE(a[2], p.accel.range + 1e-9);
}

TEST(ImuModel, per_run_errors_follow_the_seed) {
  ImuParams p;
  auto first_reading = [&](uint64_t seed) {
    SimRng rng(seed);
    ImuModel imu;
    imu.init(p, rng);
    imu.advance({0.0, 0.0, 0.0}, {0.0, 0.0, 9.81}, 1e-3);
    std::array<double, 3> g{}, a{};
    imu.sample(rng, g, a);
    return g;
  };
  EXPECT_EQ(first_reading(3), first_reading(3));
  EXPECT_NE(first_reading(3), first_reading(4));
}

}  // namespace
}  // namespace poise::sim
