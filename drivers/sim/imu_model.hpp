#pragma once
// The neck IMU as its chips report it (docs/method.md §1): ITG-3200 gyro and ADXL345 accelerometer.
// The physics gives the true angular rate and specific force at the IMU site, in the IMU frame (the
// imu link's frame: x forward, y left, z up). Each chip adds, in this order: a fixed bias and
// scale-factor error drawn once per run from the seed, a first-order low-pass (the chip's digital
// filter), white noise, clipping at its range, and quantisation to its LSB.

#include <array>

#include "drivers/sim/sim_rng.hpp"

namespace poise::sim {

struct ImuAxisParams {
  double lsb = 0.0;           // one count, in the output unit
  double range = 0.0;         // full scale, +-
  double noise_sigma = 0.0;   // white noise per sample, one sigma
  double bias_sigma = 0.0;    // residual bias after calibration, drawn per run per axis
  double scale_sigma = 0.0;   // scale-factor error, drawn per run per axis (0.01 = 1 %)
  double bandwidth_hz = 0.0;  // first-order low-pass corner; 0 = none
};

struct ImuParams {
  // ITG-3200: 14.375 LSB per deg/s, +-2000 deg/s, 0.38 deg/s rms noise, DLPF 98 Hz.
  ImuAxisParams gyro{0.0012141, 34.9066, 0.0066, 0.0087, 0.02, 98.0};  // Unit: [rad/s]
  // ADXL345 full resolution: 3.9 mg/LSB, +-16 g, ~1.1 LSB noise, 50 Hz bandwidth at 100 Hz ODR.
  ImuAxisParams accel{0.038259, 156.9064, 0.042, 0.2, 0.01, 50.0};  // Unit: [m/s^2]
};

class ImuModel final {
 public:
  // Not RT-safe only in that it draws the per-run errors; allocates nothing.
  void init(const ImuParams& p, SimRng& rng);

  // RT-safe. Advances the chips' filters by dt_s with the true readings.
  void advance(const std::array<double, 3>& gyro_true_radps,
               const std::array<double, 3>& accel_true_mps2, double dt_s);

  // RT-safe. One sample of both chips, noise drawn from rng.
  void sample(SimRng& rng, std::array<double, 3>& gyro_radps, std::array<double, 3>& accel_mps2);

 private:
  static double quantise(const ImuAxisParams& a, double v);

  ImuParams p_{};
  std::array<double, 3> gyro_bias_{}, gyro_scale_{}, accel_bias_{}, accel_scale_{};
  std::array<double, 3> gyro_filt_{}, accel_filt_{};
  bool primed_ = false;
};

}  // namespace poise::sim
