// poise-bench: one cycle of the current-based push estimator and of the IMU-only detector on
// TigerBot, past start-up, on synthetic frames that alternate quiet standing and pushes (so the
// detection, window and classification paths are all exercised). Goal: ≤ 10 µs a cycle
// (docs/estimation.md).
#include <benchmark/benchmark.h>

#include <cmath>

#include "estimators/push/estimator_config.hpp"
#include "estimators/push/imu_only_detector.hpp"
#include "estimators/push/push_estimator.hpp"

namespace {

poise::SensorFrame frame_at(int k, int n_channels) {
  poise::SensorFrame f;
  const int64_t t = static_cast<int64_t>(k) * 1'000'000;
  f.current.t_rx_ns = t;
  f.current.seq = static_cast<uint32_t>(k);
  f.current.n_channels = static_cast<uint16_t>(n_channels);
  f.current.flags = 0;
  // A 0.1 s push every second after the first: the sagittal channels rise by up to 200 counts.
  const double phase = static_cast<double>(k % 1000) * 1e-3;
  const double push = k > 1000 && phase < 0.1 ? std::sin(M_PI * phase / 0.1) : 0.0;
  for (int c = 0; c < n_channels; ++c)
    f.current.counts[c] = static_cast<uint16_t>(60 + 10 * c + (k * 7 + c) % 3 + 200 * push);
  f.imu.t_rx_ns = t;
  f.imu.flags = 0;
  f.imu.gyro_radps = {0.001 * ((k % 5) - 2), -0.3 * push, 0.0};
  f.imu.accel_mps2 = {0.0, 0.0, 9.81};
  f.joints.flags = poise::kSampleMissing;
  return f;
}

// own_motion: with the robot's own motion predicted and subtracted, the command moving (both
// knees swing ±0.1 rad at 2 Hz) so that the servo tracking and the inertial torque are live.
void estimator_push_step(benchmark::State& state, bool own_motion) {
  auto cfg = poise::est::load_estimator_config(POISE_ESTIMATOR_YAML);
  cfg.own_motion.enabled = own_motion;
  poise::est::PushEstimator est;
  est.init(cfg);
  poise::JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(est.robot_model().nq());
  const auto& standing = est.robot_model().standing();
  for (int j = 0; j < cmd.n_joints; ++j) cmd.q_rad[j] = standing[j];
  const int knees[2] = {est.robot_model().joint_index("l_knee"),
                        est.robot_model().joint_index("r_knee")};
  poise::Estimate out;
  int k = 0;
  for (; k < 1000; ++k) est.step(frame_at(k, cfg.current.n_channels), cmd, k * 1'000'000LL, out);
  std::vector<poise::SensorFrame> frames;
  for (int i = 0; i < 4000; ++i) frames.push_back(frame_at(k + i, cfg.current.n_channels));
  int i = 0;
  for (auto _ : state) {
    poise::SensorFrame f = frames[i % 4000];
    const int64_t t = (k + i) * 1'000'000LL;
    f.current.t_rx_ns = f.imu.t_rx_ns = t;
    f.current.seq = static_cast<uint32_t>(k + i);
    if (own_motion)
      for (int j : knees) cmd.q_rad[j] = standing[j] + 0.1 * std::sin(4 * M_PI * (k + i) * 1e-3);
    est.step(f, cmd, t, out);
    benchmark::DoNotOptimize(out);
    ++i;
  }
}
void BM_estimator_push_step(benchmark::State& state) { estimator_push_step(state, false); }
void BM_estimator_push_step_own_motion(benchmark::State& state) {
  estimator_push_step(state, true);
}
BENCHMARK(BM_estimator_push_step);
BENCHMARK(BM_estimator_push_step_own_motion);

void BM_estimator_imu_only_step(benchmark::State& state) {
  const auto cfg = poise::est::load_estimator_config(POISE_ESTIMATOR_YAML);
  poise::est::ImuOnlyDetector det;
  det.init(cfg, poise::est::imu_torque_model(poise::model::load_robot_model(cfg.robot_yaml)));
  poise::JointCommand cmd;
  poise::Estimate out;
  std::vector<poise::SensorFrame> frames;
  for (int i = 0; i < 4000; ++i) frames.push_back(frame_at(i, cfg.current.n_channels));
  int i = 0;
  for (auto _ : state) {
    poise::SensorFrame f = frames[i % 4000];
    const int64_t t = i * 1'000'000LL;
    f.current.t_rx_ns = f.imu.t_rx_ns = t;
    det.step(f, cmd, t, out);
    benchmark::DoNotOptimize(out);
    ++i;
  }
}
BENCHMARK(BM_estimator_imu_only_step);

}  // namespace
