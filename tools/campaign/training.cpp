#include "tools/campaign/training.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "estimators/push/lda_classifier.hpp"
#include "estimators/push/logistic_training.hpp"

namespace poise::campaign {
namespace {

// Which way the push came: sagittal regions front (0) or back (1), coronal left (0) or right (1).
int direction_index(const TrialSpec& s) {
  const double a = s.from_deg * M_PI / 180.0;
  const bool coronal = s.region == 9 || s.region == 10;
  return coronal ? (std::sin(a) > 0 ? 0 : 1) : (std::cos(a) > 0 ? 0 : 1);
}

}  // namespace

TrainingReport train_from_trials(const est::EstimatorConfig& cfg,
                                 const std::vector<TrialResult>& results, double /*saturation_Nm*/,
                                 double margin,
                                 const std::vector<std::string>& magnitude_controllers) {
  TrainingReport rep;
  std::vector<est::LdaSample> samples;
  // Per region: rows of the magnitude inputs (PushFeatures::magnitude_inputs) and the target,
  // weighted by the target's inverse so that the fit minimises the relative error (the
  // campaign's figure).
  std::array<std::vector<std::array<double, est::kMagnitudeInputs + 1>>, 10> rows;
  for (const TrialResult& r : results) {
    rep.quiet_peak_current_Nm = std::max(rep.quiet_peak_current_Nm, r.quiet_peak_current_Nm);
    rep.quiet_peak_current_roll_Nm =
        std::max(rep.quiet_peak_current_roll_Nm, r.quiet_peak_current_roll_Nm);
    rep.quiet_peak_imu_ratio = std::max(rep.quiet_peak_imu_ratio, r.quiet_peak_imu);
    if (r.spec.quiet || !r.classified || r.features.empty() || r.sim_fault) continue;
    // The classifier gets one class per region and push direction (a push from the back
    // loads other joints than one from the front), reported as the region.
    samples.push_back({r.features, r.spec.region + 100 * direction_index(r.spec)});
    const bool for_magnitude = magnitude_controllers.empty() ||
                               std::find(magnitude_controllers.begin(), magnitude_controllers.end(),
                                         r.spec.controller) != magnitude_controllers.end();
    if (for_magnitude && r.true_Nm > 0 && !r.saturated) {
      std::array<double, est::kMagnitudeInputs + 1> row{};
      for (std::size_t k = 0; k < est::kMagnitudeInputs; ++k) row[k] = r.magnitude_inputs[k];
      row[est::kMagnitudeInputs] = r.true_Nm;
      rows[static_cast<std::size_t>(r.spec.region - 1)].push_back(row);
    }
  }
  rep.samples = static_cast<int>(samples.size());
  rep.params = cfg.classifier == est::ClassifierKind::kLogistic
                   ? est::train_logistic(samples, cfg.training)
                   : est::train_lda(samples, cfg.training.lda_shrinkage);
  for (int& c : rep.params.classes) c %= 100;
  constexpr auto M = static_cast<Eigen::Index>(est::kMagnitudeInputs);
  for (std::size_t k = 0; k < 10; ++k) {
    const auto& rk = rows[k];
    if (rk.size() < 2 * est::kMagnitudeInputs) {
      rep.params.magnitude[k] = cfg.trained.magnitude[k];
      continue;
    }
    Eigen::MatrixXd A(static_cast<Eigen::Index>(rk.size()), M);
    Eigen::VectorXd b(static_cast<Eigen::Index>(rk.size()));
    for (std::size_t i = 0; i < rk.size(); ++i) {
      const double w = 1.0 / rk[i][est::kMagnitudeInputs];
      for (Eigen::Index c = 0; c < M; ++c)
        A(static_cast<Eigen::Index>(i), c) = w * rk[i][static_cast<std::size_t>(c)];
      b(static_cast<Eigen::Index>(i)) = 1.0;  // w · target
    }
    // A little ridge keeps the fit sane on few samples.
    const Eigen::MatrixXd AtA = A.transpose() * A + 1e-6 * Eigen::MatrixXd::Identity(M, M);
    const Eigen::VectorXd x = AtA.ldlt().solve(A.transpose() * b);
    for (Eigen::Index c = 0; c < M; ++c)
      rep.params.magnitude[k][static_cast<std::size_t>(c)] = x(c);
  }
  rep.params.onset_Nm = margin * rep.quiet_peak_current_Nm;
  // The ramp fit's roll channels have their own statistic and the same margin over it.
  if (cfg.onset_detector == est::OnsetDetector::kRampFit)
    rep.params.onset_roll_Nm = margin * rep.quiet_peak_current_roll_Nm;
  // The IMU statistic is in units of the thresholds it ran with: scale both alike.
  rep.params.imu_gyro_radps = margin * rep.quiet_peak_imu_ratio * cfg.imu_gyro_radps;
  rep.params.imu_accel_mps2 = margin * rep.quiet_peak_imu_ratio * cfg.imu_accel_mps2;
  return rep;
}

}  // namespace poise::campaign
