#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/tanh_gaussian.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;
using Row = RowVector<double>;

// Central differences, h = 1e-6, double; bound on max |a - n| / max(1, |n|).
constexpr double kTol = 1e-6;

namespace {
Mat randn(Index r, Index c, std::mt19937_64& rng, double scale = 1.0) {
  Mat m(r, c);
  fillNormal(m, rng);
  return scale * m;
}
}  // namespace

TEST(TanhGaussian, LogProbMatchesNaiveFormulaWhereItIsAccurate) {
  std::mt19937_64 rng(40);
  const Mat mean = randn(3, 4, rng, 0.5), log_std = randn(3, 4, rng, 0.3), eps = randn(3, 4, rng);
  TanhGaussian<double> head;
  const Mat a = head.forward(mean, log_std, eps);
  const Mat u = mean.array() + log_std.array().exp() * eps.array();
  EXPECT_LT((a - Mat(u.array().tanh())).cwiseAbs().maxCoeff(), 1e-15);
  // Gaussian density of u and the change of variables a = tanh(u).
  const Mat terms = -0.5 * eps.array().square() - log_std.array() - 0.5 * std::log(2 * M_PI) -
                    (1.0 - a.array().square()).log();
  const Row naive = terms.colwise().sum();
  EXPECT_LT((head.logProb() - naive).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TanhGaussian, LogProbFiniteWhenTanhSaturates) {
  TanhGaussian<float> head;
  Matrix<float> mean(2, 1), log_std(2, 1), eps(2, 1);
  mean << 30.f, -30.f;  // tanh(u) == +-1 in float, log(1 - a^2) would be -inf
  log_std << 0.f, 0.f;
  eps << 0.f, 0.f;
  head.forward(mean, log_std, eps);
  ASSERT_TRUE(std::isfinite(head.logProb()(0)));
  // log(1 - tanh(u)^2) ~ 2 log 2 - 2|u| for large |u|.
  const double expected = 2 * (-0.5 * std::log(2 * M_PI) - (2 * std::log(2.0) - 60.0));
  EXPECT_NEAR(head.logProb()(0), expected, 1e-3);
}

TEST(TanhGaussian, GradientCheckMeanAndLogStd) {
  std::mt19937_64 rng(41);
  Mat mean = randn(3, 5, rng, 0.8), log_std = randn(3, 5, rng, 0.5);
  const Mat eps = randn(3, 5, rng);
  const Mat ra = randn(3, 5, rng);  // L = sum(ra .* a) + sum(rl .* logpi)
  const Row rl = randn(1, 5, rng);
  TanhGaussian<double> head;
  auto loss = [&] {
    const Mat& a = head.forward(mean, log_std, eps);
    return (a.array() * ra.array()).sum() + head.logProb().dot(rl);
  };
  loss();
  head.backward(ra, rl);
  const Mat dmean = head.meanGrad(), dlogstd = head.logStdGrad();
  EXPECT_LT(gradientError(dmean, numericalGradient(loss, mean)), kTol);
  EXPECT_LT(gradientError(dlogstd, numericalGradient(loss, log_std)), kTol);
}

TEST(TanhGaussian, EachUpstreamGradientAlone) {
  // Separately for dL/da and dL/dlogpi, so one cannot hide an error in the other.
  std::mt19937_64 rng(42);
  Mat mean = randn(2, 3, rng), log_std = randn(2, 3, rng, 0.5);
  const Mat eps = randn(2, 3, rng);
  TanhGaussian<double> head;
  for (int which = 0; which < 2; ++which) {
    const Mat ra = which == 0 ? randn(2, 3, rng) : Mat::Zero(2, 3);
    const Row rl = which == 1 ? Row(randn(1, 3, rng)) : Row::Zero(3);
    auto loss = [&] {
      const Mat& a = head.forward(mean, log_std, eps);
      return (a.array() * ra.array()).sum() + head.logProb().dot(rl);
    };
    loss();
    head.backward(ra, rl);
    const Mat dmean = head.meanGrad(), dlogstd = head.logStdGrad();
    EXPECT_LT(gradientError(dmean, numericalGradient(loss, mean)), kTol) << which;
    EXPECT_LT(gradientError(dlogstd, numericalGradient(loss, log_std)), kTol) << which;
  }
}

TEST(TanhGaussian, LogStdClampedToRlkitRangeWithZeroGradientOutside) {
  Mat mean = Mat::Constant(1, 3, 0.1), log_std(1, 3), eps = Mat::Constant(1, 3, 0.5);
  log_std << 3.0, -25.0, 0.0;
  TanhGaussian<double> head;
  head.forward(mean, log_std, eps);
  EXPECT_NEAR(head.stdDev()(0), std::exp(2.0), 1e-12);
  EXPECT_NEAR(head.stdDev()(1), std::exp(-20.0), 1e-20);
  head.backward(Mat::Ones(1, 3), Row::Ones(3));
  EXPECT_EQ(head.logStdGrad()(0), 0.0);
  EXPECT_EQ(head.logStdGrad()(1), 0.0);
  EXPECT_NE(head.logStdGrad()(2), 0.0);
  EXPECT_NE(head.meanGrad()(0), 0.0);  // the mean still gets its gradient
}

TEST(TanhGaussian, DeterministicModeIsTanhOfMeanAndKeepsSampleState) {
  std::mt19937_64 rng(43);
  const Mat mean = randn(2, 3, rng), log_std = randn(2, 3, rng), eps = randn(2, 3, rng);
  TanhGaussian<double> head;
  const Mat a = head.forward(mean, log_std, eps);
  EXPECT_EQ(head.deterministic(mean), Mat(mean.array().tanh()));
  EXPECT_EQ(head.action(), a);
}

TEST(TanhGaussian, ShapeErrorsThrow) {
  TanhGaussian<double> head;
  EXPECT_THROW(head.forward(Mat::Zero(2, 3), Mat::Zero(2, 4), Mat::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(head.forward(Mat::Zero(2, 3), Mat::Zero(2, 3), Mat::Zero(3, 3)), std::invalid_argument);
  head.forward(Mat::Zero(2, 3), Mat::Zero(2, 3), Mat::Zero(2, 3));
  EXPECT_THROW(head.backward(Mat::Zero(2, 3), Row::Zero(2)), std::invalid_argument);
  EXPECT_THROW(head.backward(Mat::Zero(3, 3), Row::Zero(3)), std::invalid_argument);
}
