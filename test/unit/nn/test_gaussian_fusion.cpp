#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "cemrl/nn/gaussian_fusion.h"
#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/random.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;

// Central differences, h = 1e-6, double; bound on max |a - n| / max(1, |n|).
constexpr double kTol = 1e-6;

namespace {
Mat randn(Index r, Index c, std::mt19937_64& rng) {
  Mat m(r, c);
  fillNormal(m, rng);
  return m;
}
Mat randVar(Index r, Index c, std::mt19937_64& rng) {
  Mat m(r, c);
  fillUniform(m, rng, 0.2, 2.0);
  return m;
}
}  // namespace

TEST(GaussianFusion, OneFactorGivesItselfBack) {
  std::mt19937_64 rng(50);
  const Mat m = randn(4, 3, rng), v = randVar(4, 3, rng);
  GaussianFusion<double> fusion(1);
  fusion.forward(m, v);
  EXPECT_LT((fusion.mean() - m).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((fusion.variance() - v).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(GaussianFusion, TwoEqualFactorsHalveTheVariance) {
  Mat m(2, 2), v(2, 2);
  m << 0.3, 0.3, -1.0, -1.0;
  v << 0.8, 0.8, 2.0, 2.0;
  GaussianFusion<double> fusion(2);
  fusion.forward(m, v);
  EXPECT_NEAR(fusion.variance()(0), 0.4, 1e-15);
  EXPECT_NEAR(fusion.variance()(1), 1.0, 1e-15);
  EXPECT_NEAR(fusion.mean()(0), 0.3, 1e-15);
  EXPECT_NEAR(fusion.mean()(1), -1.0, 1e-15);
}

TEST(GaussianFusion, MatchesClosedFormForTwoFactors) {
  Mat m(1, 2), v(1, 2);
  m << 1.0, 4.0;
  v << 1.0, 3.0;
  GaussianFusion<double> fusion(2);
  fusion.forward(m, v);
  EXPECT_NEAR(fusion.variance()(0), 0.75, 1e-15);                   // 1 / (1 + 1/3)
  EXPECT_NEAR(fusion.mean()(0), 0.75 * (1.0 + 4.0 / 3.0), 1e-15);  // 1.75
}

TEST(GaussianFusion, PermutationInvariantWithinASampleOnly) {
  std::mt19937_64 rng(51);
  const Index n = 5, b = 3;
  const Mat m = randn(2, n * b, rng), v = randVar(2, n * b, rng);
  GaussianFusion<double> fusion(n);
  fusion.forward(m, v);
  const Mat mu = fusion.mean(), var = fusion.variance();
  // Reverse the factor order inside every sample.
  Mat mp(2, n * b), vp(2, n * b);
  for (Index j = 0; j < b; ++j)
    for (Index k = 0; k < n; ++k) {
      mp.col(j * n + k) = m.col(j * n + n - 1 - k);
      vp.col(j * n + k) = v.col(j * n + n - 1 - k);
    }
  fusion.forward(mp, vp);
  EXPECT_LT((fusion.mean() - mu).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((fusion.variance() - var).cwiseAbs().maxCoeff(), 1e-14);
  // Samples are separate: fusing only the first sample's factors gives column 0.
  fusion.forward(m.leftCols(n), v.leftCols(n));
  EXPECT_LT((fusion.mean() - mu.col(0)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(GaussianFusion, GradientCheckFactorMeansAndVariances) {
  std::mt19937_64 rng(52);
  const Index n = 4, b = 3, r = 3;  // e.g. K = 3 classes, D = 1
  Mat m = randn(r, n * b, rng), v = randVar(r, n * b, rng);
  const Mat rm = randn(r, b, rng), rv = randn(r, b, rng);
  GaussianFusion<double> fusion(n);
  auto loss = [&] {
    fusion.forward(m, v);
    return (fusion.mean().array() * rm.array()).sum() + (fusion.variance().array() * rv.array()).sum();
  };
  loss();
  fusion.backward(rm, rv);
  const Mat dm = fusion.factorMeanGrad(), dv = fusion.factorVarianceGrad();
  EXPECT_LT(gradientError(dm, numericalGradient(loss, m)), kTol);
  EXPECT_LT(gradientError(dv, numericalGradient(loss, v)), kTol);
}

TEST(GaussianFusion, ShapeErrorsThrow) {
  GaussianFusion<double> fusion(3);
  EXPECT_THROW(GaussianFusion<double>(0), std::invalid_argument);
  EXPECT_THROW(fusion.forward(Mat::Ones(2, 7), Mat::Ones(2, 7)), std::invalid_argument);
  EXPECT_THROW(fusion.forward(Mat::Ones(2, 6), Mat::Ones(2, 3)), std::invalid_argument);
  fusion.forward(Mat::Ones(2, 6), Mat::Ones(2, 6));
  EXPECT_THROW(fusion.backward(Mat::Ones(2, 6), Mat::Ones(2, 2)), std::invalid_argument);
  EXPECT_THROW(fusion.backward(Mat::Ones(2, 2), Mat::Ones(3, 2)), std::invalid_argument);
}
