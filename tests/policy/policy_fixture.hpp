#pragma once
// The TigerBot controller settings, pose table and joints, loaded once for all tests, and
// small builders of synthetic estimates.
#include <string>

#include "policy/balance/make_controller.hpp"

namespace poise::policy::test {

inline const std::string kConfig = std::string(POISE_SOURCE_DIR) + "/config/policy/poise.yaml";

inline const PolicySetup& setup() {
  static const PolicySetup s = load_policy_setup(kConfig);
  return s;
}

// The shipped settings with the damped law's thresholds at the synthetic pushes' scale (onset
// 0.5 N·m, full pose at 2 N·m) and the body feedback off: for tests of the law, the poses and
// the return, which the shipped (simulator-tuned) thresholds and the gyro feedback would mask.
inline const PolicyConfig& law_cfg() {
  static const PolicyConfig c = [] {
    PolicyConfig k = setup().cfg;
    k.damped.onset_Nm = 0.5;
    k.damped.full_Nm = 2.0;
    k.feedback = FeedbackSettings{};
    k.feedback.ankle_kd_pitch = k.feedback.hip_kd_pitch = 0.0;
    return k;
  }();
  return c;
}

inline Estimate quiet() {
  Estimate e;
  e.flags = 0;
  return e;
}

// A sagittal push of tau_Nm rising at rate_Nmps, falling in direction dir (+1 forwards).
inline Estimate sagittal(double tau_Nm, double rate_Nmps, int8_t dir, double pitch_rate = 0) {
  Estimate e = quiet();
  e.sagittal_Nm = tau_Nm;
  e.sagittal_rate_Nmps = rate_Nmps;
  e.sagittal_counts = tau_Nm / 0.0021;
  e.sagittal_counts_dif = rate_Nmps * 0.005 / 0.0021;
  e.sagittal_dir = dir;
  e.pitch_rate_radps = pitch_rate;
  e.region = PushRegion::kR1;
  return e;
}

inline constexpr int64_t kDt_ns = 5'000'000;  // 200 Hz

}  // namespace poise::policy::test
