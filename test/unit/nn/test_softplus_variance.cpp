#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/softplus_variance.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;

// Central differences, h = 1e-6, double; bound on max |a - n| / max(1, |n|).
constexpr double kTol = 1e-6;

TEST(SoftplusVariance, ValueHasTheFloor) {
  SoftplusVariance<float> head;
  EXPECT_FLOAT_EQ(head.floor(), 1e-7f);
  Matrix<float> x(3, 1);
  x << -200.f, 0.f, 50.f;
  const Matrix<float> v = head.forward(x);
  EXPECT_FLOAT_EQ(v(0), 1e-7f);  // softplus underflows to 0, the floor remains
  EXPECT_NEAR(v(1), std::log(2.f) + 1e-7f, 1e-7f);
  EXPECT_FLOAT_EQ(v(2), 50.f);
  SoftplusVariance<double> custom(0.01);
  EXPECT_NEAR(custom.forward(Mat::Constant(1, 1, -100.0))(0), 0.01, 1e-15);
  EXPECT_THROW(SoftplusVariance<double>(-1.0), std::invalid_argument);
}

TEST(SoftplusVariance, GradientCheck) {
  std::mt19937_64 rng(60);
  Mat x(4, 5);
  fillNormal(x, rng);
  x *= 3.0;
  Mat r(4, 5);
  fillNormal(r, rng);
  SoftplusVariance<double> head;
  auto loss = [&] { return (head.forward(x).array() * r.array()).sum(); };
  head.forward(x);
  const Mat analytic = head.backward(r);
  EXPECT_LT(gradientError(analytic, numericalGradient(loss, x)), kTol);
  EXPECT_THROW(head.backward(Mat::Zero(4, 4)), std::invalid_argument);
}
