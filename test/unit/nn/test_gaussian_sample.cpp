#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "cemrl/nn/gaussian_sample.h"
#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/random.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;

// Central differences, h = 1e-6, double; bound on max |a - n| / max(1, |n|).
constexpr double kTol = 1e-6;

TEST(GaussianSample, UsesTheStandardDeviationNotTheVariance) {
  Mat mu(1, 1), var(1, 1), eps(1, 1);
  mu << 1.0;
  var << 4.0;
  eps << 0.5;
  GaussianSample<double> s;
  EXPECT_DOUBLE_EQ(s.forward(mu, var, eps)(0), 2.0);  // 1 + sqrt(4) * 0.5, not 1 + 4 * 0.5
}

TEST(GaussianSample, GradientCheck) {
  std::mt19937_64 rng(70);
  Mat mu(3, 4), var(3, 4), eps(3, 4), r(3, 4);
  fillNormal(mu, rng);
  fillUniform(var, rng, 0.1, 2.0);
  fillNormal(eps, rng);
  fillNormal(r, rng);
  GaussianSample<double> s;
  auto loss = [&] { return (s.forward(mu, var, eps).array() * r.array()).sum(); };
  loss();
  s.backward(r);
  const Mat dmu = s.meanGrad(), dvar = s.varianceGrad();
  EXPECT_LT(gradientError(dmu, numericalGradient(loss, mu)), kTol);
  EXPECT_LT(gradientError(dvar, numericalGradient(loss, var)), kTol);
}

TEST(GaussianSample, ShapeErrorsThrow) {
  GaussianSample<double> s;
  EXPECT_THROW(s.forward(Mat::Ones(2, 3), Mat::Ones(2, 2), Mat::Ones(2, 3)), std::invalid_argument);
  s.forward(Mat::Ones(2, 3), Mat::Ones(2, 3), Mat::Ones(2, 3));
  EXPECT_THROW(s.backward(Mat::Ones(3, 2)), std::invalid_argument);
}
