// poise-bench: one cycle of each controller (law + state machine + pose blend + limiter) on a
// recorded-like push: a sagittal torque pulse with gyro, repeated so the machine cycles
// through all its states.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "policy/balance/make_controller.hpp"

namespace {

poise::Estimate push_estimate(int64_t cycle) {
  poise::Estimate e;
  e.flags = 0;
  const double t = static_cast<double>(cycle % 400) * 0.005;  // a push every 2 s at 200 Hz
  const double pulse = t < 0.3 ? std::sin(t / 0.3 * 3.14159) : 0.0;
  e.sagittal_Nm = 2.0 * pulse;
  e.sagittal_rate_Nmps = t < 0.3 ? 2.0 * std::cos(t / 0.3 * 3.14159) * 3.14159 / 0.3 : 0.0;
  e.coronal_Nm = 0.6 * pulse;
  e.coronal_rate_Nmps = 0.3 * e.sagittal_rate_Nmps;
  e.sagittal_counts = e.sagittal_Nm / 0.0021;
  e.sagittal_counts_dif = e.sagittal_rate_Nmps * 0.005 / 0.0021;
  e.coronal_counts = e.coronal_Nm / 0.0021;
  e.coronal_counts_dif = e.coronal_rate_Nmps * 0.005 / 0.0021;
  e.sagittal_dir = -1;
  e.coronal_dir = 1;
  e.pitch_rate_radps = -0.8 * pulse;
  e.tilt_pitch_rad = -0.1 * pulse;
  e.region = poise::PushRegion::kR1;
  return e;
}

void BM_policy_step(benchmark::State& st, const char* name) {
  static const poise::policy::PolicySetup setup =
      poise::policy::load_policy_setup(POISE_POLICY_CONFIG);
  auto ctl = poise::policy::make_controller(name, setup.joints, setup.table, setup.cfg, &*setup.robot);
  poise::SensorFrame in{};
  poise::PolicyOutput out{};
  int64_t cycle = 0;
  for (auto _ : st) {
    const poise::Estimate e = push_estimate(cycle);
    ctl->step(e, in, cycle * 5'000'000, out);
    benchmark::DoNotOptimize(out);
    ++cycle;
  }
}

BENCHMARK_CAPTURE(BM_policy_step, poise, "poise");
BENCHMARK_CAPTURE(BM_policy_step, thesis, "thesis");
BENCHMARK_CAPTURE(BM_policy_step, passive, "passive");
BENCHMARK_CAPTURE(BM_policy_step, ankle, "ankle");
BENCHMARK_CAPTURE(BM_policy_step, hip, "hip");
BENCHMARK_CAPTURE(BM_policy_step, imu_step, "imu_step");

// The capture step at 1 kHz: every 4 s a backward fall that the stance cannot hold
// (tilt and rate as the simulated robot shows them 0.1 s into a 15 N·m chest push), so the step
// runs decision, swing, landing and the return step once per 4000 cycles. max_cpu_ns: the slowest
// cycle seen in the thread's CPU time (the decision and the phase changes solve the most IK; wall
// time on a shared machine would measure preemption).
poise::Estimate falling_estimate(int64_t cycle) {
  poise::Estimate e;
  e.flags = 0;
  const double t = static_cast<double>(cycle % 4000) * 0.001;
  if (t > 1.5 && t < 1.7) {
    // The push's first cycle is the estimator's onset, and the torso accelerates the way it
    // turns (a push high on the body, push_height.hpp): what a step answer is decided on.
    e.push_onset = cycle % 4000 == 1501;
    e.accel_fwd_mps2 = -6.0;  // a chest push's (StepSettings::answer_high_mps2)
    e.pitch_rate_radps = -1.5;
    e.tilt_pitch_rad = -1.5 * (t - 1.5);
    e.sagittal_Nm = 8.0;
    e.sagittal_dir = -1;
    e.push_active = true;
    e.region = poise::PushRegion::kR1;
  }
  return e;
}

// Steps ctl through falling_estimate's pushes at 1 kHz, one cycle per benchmark iteration:
// the slowest cycle's thread CPU time (from the second push on: the first warms the caches)
// as max_cpu_ns, and the cycles `counted` picks (from their output) under `counter`.
template <typename Counted>
void run_falling_cycles(benchmark::State& st, poise::PolicyStage& ctl, const char* counter,
                        Counted counted) {
  poise::SensorFrame in{};
  poise::PolicyOutput out{};
  int64_t cycle = 0, count = 0, worst_ns = 0;
  for (auto _ : st) {
    const poise::Estimate e = falling_estimate(cycle);
    timespec a{}, b{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
    ctl.step(e, in, cycle * 1'000'000, out);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
    if (cycle >= 4000)
      worst_ns = std::max<int64_t>(worst_ns, (b.tv_sec - a.tv_sec) * 1'000'000'000 +
                                               (b.tv_nsec - a.tv_nsec));
    count += counted(out);
    benchmark::DoNotOptimize(out);
    ++cycle;
  }
  st.counters["max_cpu_ns"] = static_cast<double>(worst_ns);
  st.counters[counter] = static_cast<double>(count);
}

void BM_capture_step(benchmark::State& st, const char* name) {
  static const poise::policy::PolicySetup setup =
      poise::policy::load_policy_setup(POISE_POLICY_CONFIG);
  auto ctl = poise::policy::make_controller(name, setup.joints, setup.table, setup.cfg,
                                            &*setup.robot);
  run_falling_cycles(st, *ctl, "steps", [](const poise::PolicyOutput& out) {
    return out.transition && out.state == poise::BalanceState::kStepping;
  });
}

BENCHMARK_CAPTURE(BM_capture_step, poise, "poise")->Iterations(40000);
BENCHMARK_CAPTURE(BM_capture_step, imu_step, "imu_step")->Iterations(40000);

// poise playing the shipped step table's answers (step.enabled, capture step off): ten whole
// answers and their returns, a hard backward fall every 4 s.
void BM_step_answer(benchmark::State& st) {
  static const poise::policy::PolicySetup setup =
      poise::policy::load_policy_setup(POISE_POLICY_CONFIG);
  static const poise::policy::StepTable table =
      poise::policy::load_step_table(POISE_STEP_TABLE, setup.joints);
  poise::policy::PolicyConfig cfg = setup.cfg;
  cfg.step.enabled = true;
  cfg.step.capture = false;
  auto ctl = poise::policy::make_controller("poise", setup.joints, setup.table, cfg,
                                            &*setup.robot, &table);
  run_falling_cycles(st, *ctl, "answers", [](const poise::PolicyOutput& out) {
    return out.transition && out.reason == poise::TransitionReason::kHardPush;
  });
}
BENCHMARK(BM_step_answer)->Iterations(40000);

}  // namespace
