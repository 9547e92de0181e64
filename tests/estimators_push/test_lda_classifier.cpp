#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <random>
#include <utility>
#include <vector>

#include "estimators/push/lda_classifier.hpp"
#include "estimators/push/logistic_training.hpp"
#include "estimators/push/rule_classifier.hpp"

namespace poise::est {
namespace {

// Three regions with distinct per-channel patterns, noisy, 11 channels.
PushFeatures pattern(int region, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.03);
  PushFeatures f;
  f.n_channels = 11;
  for (int c = 0; c < 10; ++c) f.peak_Nm[c] = 0.05 + std::abs(noise(rng));
  if (region == 1) {
    f.peak_Nm[0] = 1.0;
    f.peak_Nm[5] = 1.0;
  }
  if (region == 5) {
    f.peak_Nm[5] = 1.2;
  }
  if (region == 9) {
    f.peak_Nm[1] = 0.9;
    f.peak_Nm[6] = 0.5;
  }
  for (int c = 0; c < 10; ++c) f.peak_Nm[c] *= 1.0 + noise(rng);
  f.peak_signed_Nm = f.peak_Nm;
  f.gyro_peak_radps = 0.1;
  f.leg_sum_Nm = 0;
  for (int c = 0; c < 10; ++c) f.leg_sum_Nm += f.peak_Nm[c];
  f.pitch_int_rad = region == 9 ? 0.001 : -0.01;
  f.roll_int_rad = region == 9 ? 0.01 : 0.0005;
  return f;
}

std::vector<double> vec(const PushFeatures& f) {
  std::vector<double> x(PushFeatures::size(f.n_channels));
  f.to_vector(x);
  return x;
}

// n patterns of each region, drawn round-robin over the regions.
std::vector<LdaSample> samples(std::mt19937& rng, int n, std::initializer_list<int> regions) {
  std::vector<LdaSample> out;
  for (int k = 0; k < n; ++k)
    for (int r : regions) out.push_back({vec(pattern(r, rng)), r});
  return out;
}

// Fifty fresh patterns of each of R1, R5, R9: how many the classifier names right, of how many.
std::pair<int, int> right_of_fresh(const TrainedParams& p, std::mt19937& rng) {
  int right = 0, total = 0;
  for (int k = 0; k < 50; ++k)
    for (int r : {1, 5, 9}) {
      right += classify_by_lda(p, pattern(r, rng)) == static_cast<PushRegion>(r);
      ++total;
    }
  return {right, total};
}

TEST(LdaClassifier, trained_on_separable_patterns_classifies_new_ones) {
  std::mt19937 rng(1);
  const TrainedParams p = train_lda(samples(rng, 60, {1, 5, 9}), 0.1);
  ASSERT_EQ(p.classes.size(), 3u);
  const auto [right, total] = right_of_fresh(p, rng);
  EXPECT_EQ(right, total);
}

TEST(LdaClassifier, parameters_survive_a_save_and_load) {
  std::mt19937 rng(2);
  TrainedParams p = train_lda(samples(rng, 30, {1, 5, 9}), 0.1);
  p.magnitude[4] = {0.5, 1.7, 0.2, 0.3, 0.4, 0.1};
  TrainedParams::ControllerMagnitude own{"poise", p.magnitude};
  own.magnitude[2][kMagnitudeInputs - 1] = -0.25;
  p.magnitude_by_controller.push_back(own);
  const std::string path = testing::TempDir() + "/trained_test.yaml";
  save_trained_params(path, p, "test");
  const TrainedParams q = load_trained_params(path);
  std::filesystem::remove(path);
  EXPECT_DOUBLE_EQ(q.magnitude[4][1], 1.7);
  EXPECT_DOUBLE_EQ(q.magnitude[4][5], 0.1);
  // A controller's own rows, and the pooled ones for a controller without.
  ASSERT_EQ(q.magnitude_by_controller.size(), 1u);
  EXPECT_DOUBLE_EQ(q.magnitude_for("poise")[2][kMagnitudeInputs - 1], -0.25);
  EXPECT_DOUBLE_EQ(q.magnitude_for("poise")[4][1], 1.7);
  EXPECT_DOUBLE_EQ(q.magnitude_for("hold")[2][kMagnitudeInputs - 1], 0.0);
  EXPECT_EQ(q.method, "lda");
  for (int k = 0; k < 20; ++k) {
    const PushFeatures f = pattern(1 + 4 * (k % 3), rng);
    EXPECT_EQ(classify_by_lda(p, f), classify_by_lda(q, f));
  }
}

TEST(LdaClassifier, refuses_features_of_the_wrong_size) {
  std::mt19937 rng(3);
  const TrainedParams p = train_lda(samples(rng, 10, {1, 5}), 0.1);
  PushFeatures f = pattern(1, rng);
  f.n_channels = 9;
  EXPECT_EQ(classify_by_lda(p, f), PushRegion::kNone);
  EXPECT_THROW(train_lda({{vec(pattern(1, rng)), 1}}, 0.1), std::invalid_argument);
}

TEST(LogisticTraining, trained_on_separable_patterns_classifies_new_ones) {
  std::mt19937 rng(3);
  const std::vector<LdaSample> train = samples(rng, 60, {1, 5, 9});
  const TrainingParams tp;
  const TrainedParams p = train_logistic(train, tp);
  EXPECT_EQ(p.method, "logistic");
  ASSERT_EQ(p.classes.size(), 3u);
  const auto [right, total] = right_of_fresh(p, rng);
  EXPECT_EQ(right, total);
  // Deterministic: the same samples give the same weights.
  const TrainedParams q = train_logistic(train, tp);
  EXPECT_EQ(p.w, q.w);
  EXPECT_EQ(p.b, q.b);
}

TEST(LogisticTraining, fits_a_boundary_a_shared_covariance_cannot) {
  // Two classes with the same mean in x0 but different spreads along it, told apart by x1 only
  // where the spread says so: logistic regression weighs x1, as the data ask.
  std::mt19937 rng(4);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<LdaSample> train, test;
  for (int k = 0; k < 400; ++k) {
    const int r = 1 + 4 * (k % 2);
    const double x1 = (r == 1 ? -1.0 : 1.0) + 0.5 * n01(rng);
    (k < 300 ? train : test).push_back({{n01(rng) * (r == 1 ? 1.0 : 3.0), x1}, r});
  }
  TrainingParams tp;
  const TrainedParams p = train_logistic(train, tp);
  int right = 0;
  for (const LdaSample& s : test) {
    double best = -1e300;
    int cls = 0;
    for (std::size_t k = 0; k < p.classes.size(); ++k) {
      double z = p.b[k];
      for (int i = 0; i < 2; ++i)
        z += p.w[k][static_cast<std::size_t>(i)] *
             (s.x[static_cast<std::size_t>(i)] - p.feature_mean[static_cast<std::size_t>(i)]) /
             p.feature_scale[static_cast<std::size_t>(i)];
      if (z > best) best = z, cls = p.classes[k];
    }
    right += cls == s.region;
  }
  EXPECT_GT(right, 90);  // of 100: x1 alone separates them to ~98 %
}

// A push's early pattern (segment 0: the right ankle, and the right hip for a thigh push) and a
// later load that is the same for both classes and up to 50 times larger (a controller's answer
// driving every servo), which sets the window's peaks.
PushFeatures early_and_late(int region, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> push(0.5, 2.0), late(0.5, 10.0);
  PushFeatures f;
  f.n_channels = 11;
  const double s = push(rng), a = late(rng);
  std::array<double, 11> mean0{};
  mean0[5] = 0.2;
  mean0[8] = region == 4 ? 0.08 : 0.02;
  for (int q = 0; q < kFeatureSegments; ++q) {
    f.seg_n[q] = 50;
    for (int c = 0; c < 11; ++c) {
      const double m = q == 0 ? s * (mean0[c] + noise(rng)) : a * (0.5 + 0.1 * c + noise(rng));
      f.seg_sum_Nm[q][c] = 50 * m;
      f.peak_Nm[c] = std::max(f.peak_Nm[c], std::abs(m));
    }
  }
  f.peak_signed_Nm = f.peak_Nm;
  for (int c = 0; c < 10; ++c) f.leg_sum_Nm += f.peak_Nm[c];
  f.gyro_peak_radps = 0.1;
  f.pitch_int_rad = -0.01;
  return f;
}

TEST(PushFeatures, a_segment_reads_over_its_own_load_whatever_a_later_segment_carries) {
  std::mt19937 rng(5);
  const PushFeatures f = early_and_late(4, rng);
  PushFeatures g = f;  // the same push, the later load five times larger
  for (int q = 1; q < kFeatureSegments; ++q)
    for (int c = 0; c < 11; ++c) g.seg_sum_Nm[q][c] *= 5;
  for (int c = 0; c < 11; ++c) g.peak_Nm[c] *= 5;
  g.peak_signed_Nm = g.peak_Nm;
  g.leg_sum_Nm *= 5;
  const std::vector<double> x = vec(f), y = vec(g);
  ASSERT_EQ(x.size(), 120u);
  const int own = 11 + 5 + kFeatureSegments * 14;  // where the segments over their own load begin
  // Over the window's peak sum the first segment shrinks five times ...
  EXPECT_NEAR(y[16 + 5], x[16 + 5] / 5, 1e-9);
  // ... over its own load it reads the same, and is that channel's share of the segment's load.
  for (int c = 0; c < 11; ++c) EXPECT_NEAR(y[own + c], x[own + c], 1e-9);
  EXPECT_NEAR(y[own + 11], x[own + 11], 1e-9);
  EXPECT_NEAR(x[own + 5], f.seg_sum_Nm[0][5] / 50 / (f.segment_own_load_Nm(0) + 1e-6), 1e-12);
  EXPECT_NEAR(std::exp(x[own + 11]), f.segment_own_load_Nm(0) + 1e-6, 1e-9);
  // The later segment's load grows by ln 5, its pattern does not change.
  const int last = own + (kFeatureSegments - 1) * 12;
  EXPECT_NEAR(y[last + 11] - x[last + 11], std::log(5.0), 1e-6);
  EXPECT_NEAR(y[last + 3], x[last + 3], 1e-9);
}

TEST(LogisticTraining, tells_a_thigh_push_from_a_shin_push_under_a_later_load_that_sets_the_peaks) {
  std::mt19937 rng(6);
  std::vector<LdaSample> train, test;
  for (int k = 0; k < 400; ++k) {
    const int r = 4 + k % 2;
    (k < 300 ? train : test).push_back({vec(early_and_late(r, rng)), r});
  }
  const int own = 11 + 5 + kFeatureSegments * 14;
  // The same classifier on the vector without the segments over their own load.
  auto without_own = [&](std::vector<LdaSample> v) {
    for (LdaSample& s : v) s.x.resize(static_cast<std::size_t>(own));
    return v;
  };
  const TrainingParams tp;
  auto right_of = [](const TrainedParams& p, const std::vector<LdaSample>& v) {
    int right = 0;
    for (const LdaSample& s : v) {
      double best = -1e300;
      int cls = 0;
      for (std::size_t k = 0; k < p.classes.size(); ++k) {
        double z = p.b[k];
        for (std::size_t i = 0; i < s.x.size(); ++i)
          z += p.w[k][i] * (s.x[i] - p.feature_mean[i]) / p.feature_scale[i];
        if (z > best) best = z, cls = p.classes[k];
      }
      right += cls == s.region;
    }
    return right;
  };
  const int with = right_of(train_logistic(train, tp), test);
  const int without = right_of(train_logistic(without_own(train), tp), without_own(test));
  EXPECT_GE(with, 97) << "without " << without;  // of 100
  EXPECT_LT(without, with - 5) << "with " << with << ", without " << without;
}

TEST(LogisticTraining, refuses_one_class_and_mixed_sizes) {
  const TrainingParams tp;
  EXPECT_THROW(train_logistic({{{1.0, 2.0}, 1}, {{1.5, 2.0}, 1}}, tp), std::invalid_argument);
  EXPECT_THROW(train_logistic({{{1.0, 2.0}, 1}, {{1.5}, 5}}, tp), std::invalid_argument);
}

}  // namespace
}  // namespace poise::est
