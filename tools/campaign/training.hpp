#pragma once
// What `poise-campaign --train OUT` learns from its trials (run on training seeds only; the
// figures are measured with other seeds): the linear classifier over the push features (as the
// estimator YAML's classifier.kind says: a linear discriminant or logistic regression, with
// classifier.training's settings), the per-region regression from the window's features to the
// push's torque about the feet (least squares on the relative error), and both detectors'
// thresholds set to the same margin over the largest value their statistic reached in quiet
// standing.

#include <string>
#include <vector>

#include "estimators/push/estimator_config.hpp"
#include "tools/campaign/trial.hpp"

namespace poise::campaign {

// Both detectors' thresholds: this margin × the largest value their statistic reached in quiet
// standing (poise-campaign --train and poise-train alike).
inline constexpr double kThresholdMargin = 1.3;

struct TrainingReport {
  est::TrainedParams params;
  int samples = 0;
  double quiet_peak_current_Nm = 0, quiet_peak_imu_ratio = 0;
  double quiet_peak_current_roll_Nm = 0;  // kRampFit's roll statistic
};

// Not RT. margin: thresholds = margin × quiet peak. The classifier and the thresholds learn from
// every trial; the magnitude regression only from the trials of magnitude_controllers (empty:
// every trial). Throws std::invalid_argument when the trials hold fewer than two regions.
TrainingReport train_from_trials(const est::EstimatorConfig& cfg,
                                 const std::vector<TrialResult>& results, double saturation_Nm,
                                 double margin,
                                 const std::vector<std::string>& magnitude_controllers = {});

}  // namespace poise::campaign
