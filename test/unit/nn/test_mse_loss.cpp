#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/mse_loss.h"
#include "cemrl/nn/random.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;

// Central differences, h = 1e-6, double; bound on max |a - n| / max(1, |n|).
constexpr double kTol = 1e-6;

TEST(MseLoss, ValueIsHalfSquaredNormAveragedOverBatch) {
  Mat yhat(2, 2), y(2, 2);
  yhat << 1, 0, 2, 3;
  y << 0, 0, 0, 1;
  MseLoss<double> loss;
  // columns: 0.5*(1 + 4) = 2.5 and 0.5*(0 + 4) = 2; mean 2.25.
  EXPECT_DOUBLE_EQ(loss.forward(yhat, y), 2.25);
  EXPECT_DOUBLE_EQ(loss.forwardPerSample(yhat, y)(0), 2.5);
  EXPECT_DOUBLE_EQ(loss.forwardPerSample(yhat, y)(1), 2.0);
}

TEST(MseLoss, GradientCheck) {
  std::mt19937_64 rng(30);
  Mat yhat(3, 6), y(3, 6);
  fillNormal(yhat, rng);
  fillNormal(y, rng);
  MseLoss<double> loss;
  auto f = [&] { return 0.7 * loss.forward(yhat, y); };
  loss.forward(yhat, y);
  const Mat analytic = loss.backward(0.7);
  EXPECT_LT(gradientError(analytic, numericalGradient(f, yhat)), kTol);
}

TEST(MseLoss, PerSampleWeightedGradientCheck) {
  std::mt19937_64 rng(31);
  Mat yhat(3, 6), y(3, 6);
  RowVector<double> w(6);
  fillNormal(yhat, rng);
  fillNormal(y, rng);
  fillUniform(w, rng, 0.0, 1.0);
  MseLoss<double> loss;
  auto f = [&] { return loss.forwardPerSample(yhat, y).dot(w); };
  loss.forwardPerSample(yhat, y);
  const Mat analytic = loss.backwardPerSample(w);
  EXPECT_LT(gradientError(analytic, numericalGradient(f, yhat)), kTol);
}

TEST(MseLoss, ShapeErrorsThrow) {
  MseLoss<double> loss;
  EXPECT_THROW(loss.forward(Mat::Zero(3, 4), Mat::Zero(3, 5)), std::invalid_argument);
  loss.forward(Mat::Zero(3, 4), Mat::Zero(3, 4));
  EXPECT_THROW(loss.backwardPerSample(RowVector<double>::Zero(5)), std::invalid_argument);
}
