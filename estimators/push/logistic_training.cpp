#include "estimators/push/logistic_training.hpp"

#include <Eigen/Dense>
#include <map>
#include <stdexcept>

namespace poise::est {

TrainedParams train_logistic(const std::vector<LdaSample>& samples, const TrainingParams& tp) {
  if (samples.empty()) throw std::invalid_argument("train_logistic: no samples");
  const auto n = static_cast<Eigen::Index>(samples.front().x.size());
  const auto N = static_cast<Eigen::Index>(samples.size());
  std::map<int, Eigen::Index> class_index;
  for (const LdaSample& s : samples) {
    if (static_cast<Eigen::Index>(s.x.size()) != n)
      throw std::invalid_argument("train_logistic: feature sizes differ");
    class_index.emplace(s.region, 0);
  }
  if (class_index.size() < 2) throw std::invalid_argument("train_logistic: fewer than two classes");
  Eigen::Index K = 0;
  for (auto& [label, k] : class_index) k = K++;

  // Standardised features, one row a sample; one-hot targets.
  Eigen::MatrixXd Z(N, n), Y = Eigen::MatrixXd::Zero(N, K);
  for (Eigen::Index i = 0; i < N; ++i) {
    const LdaSample& s = samples[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < n; ++j) Z(i, j) = s.x[static_cast<std::size_t>(j)];
    Y(i, class_index.at(s.region)) = 1.0;
  }
  const Eigen::RowVectorXd mean = Z.colwise().mean();
  Eigen::RowVectorXd scale =
      ((Z.rowwise() - mean).array().square().colwise().sum() / static_cast<double>(N)).sqrt();
  for (Eigen::Index j = 0; j < n; ++j)
    if (scale[j] < 1e-9) scale[j] = 1.0;
  Z = (Z.rowwise() - mean).array().rowwise() / scale.array();

  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(K, n);
  Eigen::RowVectorXd b = Eigen::RowVectorXd::Zero(K);
  const double inv_N = 1.0 / static_cast<double>(N);
  for (int it = 0; it < tp.logistic_iterations; ++it) {
    Eigen::MatrixXd S = (Z * W.transpose()).rowwise() + b;
    // Softmax row by row, shifted by the row's largest score.
    for (Eigen::Index i = 0; i < N; ++i) {
      const double m = S.row(i).maxCoeff();
      S.row(i) = (S.row(i).array() - m).exp();
      S.row(i) /= S.row(i).sum();
    }
    const Eigen::MatrixXd G = S - Y;  // d(mean log-loss)/d(scores) · N
    W -= tp.logistic_step * (G.transpose() * Z * inv_N + tp.logistic_l2 * W);
    b -= tp.logistic_step * (G.colwise().sum() * inv_N);
  }

  TrainedParams p;
  p.method = "logistic";
  p.n_features = static_cast<int>(n);
  p.feature_mean.assign(mean.data(), mean.data() + n);
  p.feature_scale.assign(scale.data(), scale.data() + n);
  for (const auto& [label, k] : class_index) {
    p.classes.push_back(label);
    std::vector<double> w(static_cast<std::size_t>(n));
    for (Eigen::Index j = 0; j < n; ++j) w[static_cast<std::size_t>(j)] = W(k, j);
    p.w.push_back(std::move(w));
    p.b.push_back(b[k]);
  }
  return p;
}

}  // namespace poise::est
