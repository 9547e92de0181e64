#pragma once
// The thesis's location rules (docs/method.md §7.3, corrected by §13.5), as ratios of the peak
// external torque increments per joint. RT-safe, allocation-free.
//
//   coronal sum > coronal_ratio · sagittal sum          → coronal: R10 if leg rolls are close to
//                                                          the ankle rolls (knee), else R9
//   sagittal, one leg's sum > one_leg_ratio · other's   → that leg: thigh (R4 right, R6 left)
//                                                          when its hip rises, shin (R5, R7)
//                                                          when only its ankle does
//   both legs, hips small next to the ankles            → R8 (pelvis: this project's region)
//   both legs, one side larger or the body twisted      → R2 (left) / R3 (right) shoulder
//   otherwise                                           → R1 chest
//
// The twist (gyro yaw over pitch) is this project's addition: on TigerBot the waist servo hid
// which shoulder was pushed (§13.5.2); the yaw rate does not (its sign as measured, see .cpp).

#include "estimators/push/estimate.hpp"
#include "estimators/push/estimator_config.hpp"
#include "estimators/push/push_features.hpp"

namespace poise::est {

// RT-safe. channel roles from cfg.leg_channel / cfg.waist_channel.
PushRegion classify_by_rules(const EstimatorConfig& cfg, const PushFeatures& f);

}  // namespace poise::est
