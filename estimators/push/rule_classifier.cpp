#include "estimators/push/rule_classifier.hpp"

#include <cmath>

namespace poise::est {
namespace {

double peak(const EstimatorConfig& cfg, const PushFeatures& f, int leg, LegRole role) {
  const int c = cfg.leg_channel[leg][role];
  return c >= 0 ? f.peak_Nm[c] : 0.0;
}

}  // namespace

PushRegion classify_by_rules(const EstimatorConfig& cfg, const PushFeatures& f) {
  const RuleParams& p = cfg.rules;
  constexpr int L = 0, R = 1;
  constexpr double eps = 1e-6;
  double sag[2], cor[2];
  for (int leg = 0; leg < 2; ++leg) {
    sag[leg] =
        peak(cfg, f, leg, kAnklePitch) + peak(cfg, f, leg, kKnee) + peak(cfg, f, leg, kHipPitch);
    cor[leg] = peak(cfg, f, leg, kAnkleRoll) + peak(cfg, f, leg, kHipRoll);
  }
  const double S = sag[L] + sag[R], C = cor[L] + cor[R];
  if (C > p.coronal_ratio * S) {
    const double ankles = peak(cfg, f, L, kAnkleRoll) + peak(cfg, f, R, kAnkleRoll);
    const double rolls = peak(cfg, f, L, kHipRoll) + peak(cfg, f, R, kHipRoll);
    return rolls > p.knee_roll_ratio * (ankles + eps) ? PushRegion::kR10 : PushRegion::kR9;
  }
  const int big = sag[L] >= sag[R] ? L : R;
  const int small = 1 - big;
  if (sag[big] > p.one_leg_ratio * (sag[small] + eps)) {
    const bool thigh =
        peak(cfg, f, big, kHipPitch) > p.thigh_hip_ratio * (peak(cfg, f, big, kAnklePitch) + eps);
    if (big == R) return thigh ? PushRegion::kR4 : PushRegion::kR5;
    return thigh ? PushRegion::kR6 : PushRegion::kR7;
  }
  const double hips = peak(cfg, f, L, kHipPitch) + peak(cfg, f, R, kHipPitch);
  const double ankles = peak(cfg, f, L, kAnklePitch) + peak(cfg, f, R, kAnklePitch);
  if (hips < p.pelvis_hip_ratio * ankles) return PushRegion::kR8;
  // Which shoulder, from the twist: measured on the simulated robot (campaign training seeds), a
  // push on the left shoulder turns the torso so that yaw·sign(pitch) > 0; the waist servo's
  // play makes this the opposite of the bare moment of the force about the vertical.
  const double twist = f.yaw_int_rad * (f.pitch_int_rad >= 0 ? 1.0 : -1.0);
  const double twist_ratio = twist / (std::abs(f.pitch_int_rad) + eps);
  if (sag[L] > p.side_ratio * sag[R] || twist_ratio > p.yaw_side_ratio) return PushRegion::kR2;
  if (sag[R] > p.side_ratio * sag[L] || twist_ratio < -p.yaw_side_ratio) return PushRegion::kR3;
  return PushRegion::kR1;
}

}  // namespace poise::est
