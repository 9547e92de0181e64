#pragma once
// Trains the location classifier by multinomial logistic regression (poise-campaign --train with
// classifier.kind: logistic). The result is the same linear classifier as the discriminant's
// (TrainedParams: standardisation, w_k, b_k; classify_by_lda scores it in the loop), so the loop
// cost does not change; only the weights are fitted to the classes' boundaries (the mean
// log-loss with an L2 penalty) instead of derived from Gaussian classes with one shared
// covariance, which the time-course features are far from (docs/estimation.md).
//
// Not RT. Deterministic: full-batch gradient descent from zero weights with a fixed step, so the
// same samples give the same parameters on every machine.

#include <vector>

#include "estimators/push/estimator_config.hpp"
#include "estimators/push/lda_classifier.hpp"

namespace poise::est {

// Throws std::invalid_argument with fewer than two classes or inconsistent sizes. The classes
// are the samples' labels (region numbers, or any int the caller maps back).
TrainedParams train_logistic(const std::vector<LdaSample>& samples, const TrainingParams& tp);

}  // namespace poise::est
