#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "cemrl/nn/gaussian_kl.h"
#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/random.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;

// Central differences, h = 1e-6, double; bound on max |a - n| / max(1, |n|).
constexpr double kTol = 1e-6;

namespace {
double logNormal(double x, double mean, double var) {
  return -0.5 * std::log(2 * M_PI * var) - 0.5 * (x - mean) * (x - mean) / var;
}
}  // namespace

TEST(GaussianKl, ZeroForEqualDistributionsAndKnownValue) {
  Mat mu(2, 1), var(2, 1), p(2, 1), s(2, 1);
  mu << 0.3, 0.0;
  var << 0.25, 1.0;
  p << 0.3, 1.0;
  s << 0.5, 2.0;
  GaussianKl<double> kl;
  const Mat k = kl.forward(mu, var, p, s);
  EXPECT_NEAR(k(0), 0.0, 1e-15);
  // 0.5 * (1/4 + 1/4 - 1 - log(1/4)) = 0.5 * (log 4 - 0.5)
  EXPECT_NEAR(k(1), 0.5 * (std::log(4.0) - 0.5), 1e-15);
}

TEST(GaussianKl, ClosedFormMatchesMonteCarlo) {
  // KL = E_q[log q(z) - log p(z)], 2e5 samples. The estimator's standard deviation is
  // sqrt(Var[log q - log p] / n), computed alongside; require agreement within 5 of them
  // (and an absolute 1e-2 as a sanity cap).
  const double mu = 0.7, var = 0.3, p = -0.2, s = 0.8;
  GaussianKl<double> kl;
  const double closed =
      kl.forward(Mat::Constant(1, 1, mu), Mat::Constant(1, 1, var), Mat::Constant(1, 1, p),
                 Mat::Constant(1, 1, s))(0);
  std::mt19937_64 rng(80);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = mu + std::sqrt(var) * standardNormal(rng);
    const double d = logNormal(z, mu, var) - logNormal(z, p, s * s);
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
  EXPECT_LT(std::abs(mean - closed), 5 * se) << "closed " << closed << " MC " << mean;
  EXPECT_LT(std::abs(mean - closed), 1e-2);
  EXPECT_GT(closed, 0.3);  // the two distributions are clearly different
}

TEST(GaussianKl, GradientCheckPerSamplePrior) {
  std::mt19937_64 rng(81);
  Mat mu(3, 4), var(3, 4), p(3, 4), s(3, 4), r(3, 4);
  fillNormal(mu, rng);
  fillUniform(var, rng, 0.1, 2.0);
  fillNormal(p, rng);
  fillUniform(s, rng, 0.3, 1.5);
  fillNormal(r, rng);
  GaussianKl<double> kl;
  auto loss = [&] { return (kl.forward(mu, var, p, s).array() * r.array()).sum(); };
  loss();
  kl.backward(r);
  const Mat dmu = kl.meanGrad(), dvar = kl.varianceGrad(), dp = kl.priorMeanGrad(),
            ds = kl.priorStdGrad();
  EXPECT_LT(gradientError(dmu, numericalGradient(loss, mu)), kTol);
  EXPECT_LT(gradientError(dvar, numericalGradient(loss, var)), kTol);
  EXPECT_LT(gradientError(dp, numericalGradient(loss, p)), kTol);
  EXPECT_LT(gradientError(ds, numericalGradient(loss, s)), kTol);
}

TEST(GaussianKl, GradientCheckBroadcastPrior) {
  // One prior per row shared by the batch (learned p(z|k)); its gradient sums over B.
  std::mt19937_64 rng(82);
  Mat mu(2, 5), var(2, 5), p(2, 1), s(2, 1), r(2, 5);
  fillNormal(mu, rng);
  fillUniform(var, rng, 0.1, 2.0);
  fillNormal(p, rng);
  fillUniform(s, rng, 0.3, 1.5);
  fillNormal(r, rng);
  GaussianKl<double> kl;
  auto loss = [&] { return (kl.forward(mu, var, p, s).array() * r.array()).sum(); };
  loss();
  kl.backward(r);
  const Mat dmu = kl.meanGrad(), dvar = kl.varianceGrad(), dp = kl.priorMeanGrad(),
            ds = kl.priorStdGrad();
  ASSERT_EQ(dp.cols(), 1);
  ASSERT_EQ(ds.cols(), 1);
  EXPECT_LT(gradientError(dmu, numericalGradient(loss, mu)), kTol);
  EXPECT_LT(gradientError(dvar, numericalGradient(loss, var)), kTol);
  EXPECT_LT(gradientError(dp, numericalGradient(loss, p)), kTol);
  EXPECT_LT(gradientError(ds, numericalGradient(loss, s)), kTol);
}

TEST(GaussianKl, ShapeErrorsThrow) {
  GaussianKl<double> kl;
  const Mat a = Mat::Ones(2, 3);
  EXPECT_THROW(kl.forward(a, Mat::Ones(2, 4), a, a), std::invalid_argument);
  EXPECT_THROW(kl.forward(a, a, Mat::Ones(2, 2), Mat::Ones(2, 2)), std::invalid_argument);
  EXPECT_THROW(kl.forward(a, a, Mat::Ones(3, 1), Mat::Ones(3, 1)), std::invalid_argument);
  EXPECT_THROW(kl.forward(a, a, Mat::Ones(2, 1), Mat::Ones(2, 3)), std::invalid_argument);
  kl.forward(a, a, a, a);
  EXPECT_THROW(kl.backward(Mat::Ones(2, 2)), std::invalid_argument);
}
