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

// One region's magnitude regression: ridge least squares of the relative error, on the inputs
// standardised over the region's rows (an input constant over them, as the commanded motion under
// a controller that holds still, gets coefficient 0), the intercept unpenalised; the
// standardisation folded back so the estimator multiplies the raw inputs.
using MagnitudeRow = std::array<double, est::kMagnitudeInputs + 1>;  // inputs, then the target
bool fit_magnitude_row(const std::vector<MagnitudeRow>& rk, double ridge,
                       std::array<double, est::kMagnitudeInputs>& out) {
  constexpr std::size_t M = est::kMagnitudeInputs;
  constexpr std::size_t kConst = M - 1;  // the input that is always 1
  if (rk.size() < 2 * M) return false;
  const auto n = static_cast<double>(rk.size());
  std::array<double, M> mean{}, scale{};
  for (const MagnitudeRow& row : rk)
    for (std::size_t c = 0; c < kConst; ++c) mean[c] += row[c] / n;
  for (const MagnitudeRow& row : rk)
    for (std::size_t c = 0; c < kConst; ++c) scale[c] += (row[c] - mean[c]) * (row[c] - mean[c]) / n;
  for (std::size_t c = 0; c < kConst; ++c) scale[c] = std::sqrt(scale[c]);
  const auto Mi = static_cast<Eigen::Index>(M);
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rk.size()), Mi);
  for (std::size_t i = 0; i < rk.size(); ++i) {
    const double w = 1.0 / rk[i][M];  // weight 1/target: the relative error
    for (std::size_t c = 0; c < kConst; ++c)
      A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) =
          scale[c] > 1e-12 ? w * (rk[i][c] - mean[c]) / scale[c] : 0.0;
    A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(kConst)) = w;
  }
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(rk.size()));
  Eigen::MatrixXd AtA = A.transpose() * A;
  for (std::size_t c = 0; c < kConst; ++c)
    AtA(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(c)) += ridge;
  // A little more keeps the intercept's equation sane when every input is constant.
  AtA += 1e-9 * Eigen::MatrixXd::Identity(Mi, Mi);
  const Eigen::VectorXd x = AtA.ldlt().solve(A.transpose() * b);
  double intercept = x(static_cast<Eigen::Index>(kConst));
  for (std::size_t c = 0; c < kConst; ++c) {
    const double beta = scale[c] > 1e-12 ? x(static_cast<Eigen::Index>(c)) / scale[c] : 0.0;
    out[c] = beta;
    intercept -= beta * mean[c];
  }
  out[kConst] = intercept;
  return true;
}

// kRampFit's onset directions (estimator_config.hpp, OnsetDirection): per region, the principal
// directions of its pushes' unit onset changes (the eigenvectors of Σ v vᵀ: the sign of a push
// from the other side does not matter, |w · Δτ| is judged), the first and, where the pushes
// spread over a second one of at least a third its weight, the second. Sign: the largest weight
// positive.
std::vector<est::OnsetDirection> learn_onset_directions(const std::vector<TrialResult>& results,
                                                        int n_channels) {
  constexpr int kMinPushes = 5;
  constexpr double kSecondShare = 1.0 / 3.0;
  std::vector<est::OnsetDirection> out;
  const Eigen::Index n = n_channels;
  for (int region = 1; region <= 10; ++region) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
    int count = 0;
    for (const TrialResult& r : results) {
      if (r.spec.quiet || r.spec.region != region || r.sim_fault ||
          r.onset_change.size() != static_cast<std::size_t>(n_channels))
        continue;
      const Eigen::Map<const Eigen::VectorXd> v(r.onset_change.data(), n);
      S += v * v.transpose();
      ++count;
    }
    if (count < kMinPushes) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);  // ascending eigenvalues
    const Eigen::VectorXd& lambda = eig.eigenvalues();
    for (int k = 0; k < 2; ++k) {
      const Eigen::Index i = n - 1 - k;
      if (k == 1 && lambda(i) < kSecondShare * lambda(n - 1)) break;
      Eigen::VectorXd u = eig.eigenvectors().col(i);
      Eigen::Index big = 0;
      u.cwiseAbs().maxCoeff(&big);
      if (u(big) < 0) u = -u;
      u.normalize();
      est::OnsetDirection d;
      d.region = region;
      for (Eigen::Index c = 0; c < n; ++c) d.w[static_cast<std::size_t>(c)] = u(c);
      if (out.size() < static_cast<std::size_t>(est::kMaxOnsetDirections)) out.push_back(d);
    }
  }
  return out;
}

}  // namespace

TrainingReport train_from_trials(const est::EstimatorConfig& cfg,
                                 const std::vector<TrialResult>& results, double /*saturation_Nm*/,
                                 double margin,
                                 const std::vector<std::string>& magnitude_controllers) {
  TrainingReport rep;
  std::vector<est::LdaSample> samples;
  // Per region: rows of the magnitude inputs (PushFeatures::magnitude_inputs) and the target,
  // pooled over magnitude_controllers, and per controller over its own trials.
  using RegionRows = std::array<std::vector<MagnitudeRow>, 10>;
  RegionRows pooled;
  std::vector<std::pair<std::string, RegionRows>> own;
  for (const TrialResult& r : results) {
    rep.quiet_peak_current_Nm = std::max(rep.quiet_peak_current_Nm, r.quiet_peak_current_Nm);
    rep.quiet_peak_current_roll_Nm =
        std::max(rep.quiet_peak_current_roll_Nm, r.quiet_peak_current_roll_Nm);
    rep.quiet_peak_imu_ratio = std::max(rep.quiet_peak_imu_ratio, r.quiet_peak_imu);
    if (r.spec.quiet || !r.classified || r.features.empty() || r.sim_fault) continue;
    // The classifier gets one class per region and push direction (a push from the back
    // loads other joints than one from the front), reported as the region.
    samples.push_back({r.features, r.spec.region + 100 * direction_index(r.spec)});
    // Windows with a channel at full scale are trained on too: there the channel is a lower
    // bound, but the estimator meets such windows as they are (a controller that drives its
    // servos to full duty saturates most of its chest pushes on a board whose ADC ends below
    // the stall current), and the time course still carries the push.
    if (r.true_Nm <= 0) continue;
    MagnitudeRow row{};
    for (std::size_t k = 0; k < est::kMagnitudeInputs; ++k) row[k] = r.magnitude_inputs[k];
    row[est::kMagnitudeInputs] = r.true_Nm;
    const auto region = static_cast<std::size_t>(r.spec.region - 1);
    const bool for_pooled = magnitude_controllers.empty() ||
                            std::find(magnitude_controllers.begin(), magnitude_controllers.end(),
                                      r.spec.controller) != magnitude_controllers.end();
    if (for_pooled) pooled[region].push_back(row);
    auto it = std::find_if(own.begin(), own.end(),
                           [&](const auto& e) { return e.first == r.spec.controller; });
    if (it == own.end()) it = own.insert(own.end(), {r.spec.controller, RegionRows{}});
    it->second[region].push_back(row);
  }
  rep.samples = static_cast<int>(samples.size());
  rep.params = cfg.classifier == est::ClassifierKind::kLogistic
                   ? est::train_logistic(samples, cfg.training)
                   : est::train_lda(samples, cfg.training.lda_shrinkage);
  for (int& c : rep.params.classes) c %= 100;
  // A region with too few rows keeps what it had: the pooled one the running file's, a
  // controller's the pooled one.
  const double ridge = cfg.training.magnitude_ridge;
  for (std::size_t k = 0; k < 10; ++k)
    if (!fit_magnitude_row(pooled[k], ridge, rep.params.magnitude[k]))
      rep.params.magnitude[k] = cfg.trained.magnitude[k];
  // With one controller in the trials the pooled regression is its own, and every controller's.
  for (const auto& [controller, rows] : own) {
    if (own.size() < 2) break;
    est::TrainedParams::ControllerMagnitude c{controller, rep.params.magnitude};
    for (std::size_t k = 0; k < 10; ++k) fit_magnitude_row(rows[k], ridge, c.magnitude[k]);
    rep.params.magnitude_by_controller.push_back(std::move(c));
  }
  rep.params.onset_Nm = margin * rep.quiet_peak_current_Nm;
  // The ramp fit's roll channels have their own statistic and the same margin over it.
  if (cfg.onset_detector == est::OnsetDetector::kRampFit)
    rep.params.onset_roll_Nm = margin * rep.quiet_peak_current_roll_Nm;
  // The onset directions: learned from a file that has none (untuned: they are measured, not
  // judged, until the next --train sets their thresholds); kept from one that has them, with
  // the margin over each one's quiet peak in these trials, where the trials measured them.
  if (cfg.onset_detector == est::OnsetDetector::kRampFit) {
    rep.params.onset_directions = cfg.trained.onset_directions;
    if (rep.params.onset_directions.empty()) {
      rep.params.onset_directions = learn_onset_directions(results, cfg.current.n_channels);
    } else {
      const std::size_t nd = rep.params.onset_directions.size();
      std::vector<double> peak(nd, 0.0);
      bool measured = false;
      for (const TrialResult& r : results) {
        if (r.quiet_peak_direction_Nm.size() != nd) continue;
        measured = true;
        for (std::size_t k = 0; k < nd; ++k) peak[k] = std::max(peak[k], r.quiet_peak_direction_Nm[k]);
      }
      if (measured)
        for (std::size_t k = 0; k < nd; ++k) rep.params.onset_directions[k].onset_Nm = margin * peak[k];
    }
  }
  // The IMU statistic is in units of the thresholds it ran with: scale both alike.
  rep.params.imu_gyro_radps = margin * rep.quiet_peak_imu_ratio * cfg.imu_gyro_radps;
  rep.params.imu_accel_mps2 = margin * rep.quiet_peak_imu_ratio * cfg.imu_accel_mps2;
  return rep;
}

}  // namespace poise::campaign
