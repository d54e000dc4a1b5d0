#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/identity.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/relu.h"
#include "cemrl/nn/softmax.h"
#include "cemrl/nn/softplus.h"
#include "cemrl/nn/tanh.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;

namespace {
// Central differences, h = 1e-6, double; bound on max |a - n| / max(1, |n|).
constexpr double kTol = 1e-6;

Mat randn(Index r, Index c, std::mt19937_64& rng, double scale = 1.0) {
  Mat m(r, c);
  fillNormal(m, rng);
  return scale * m;
}

// dL/dx for L = sum(r .* layer(x)), analytic vs numeric, on the batch x.
template <typename Layer>
double inputGradientError(Layer& layer, Mat x, std::mt19937_64& rng) {
  const Mat r = randn(x.rows(), x.cols(), rng);
  auto loss = [&] { return (layer.forward(x).array() * r.array()).sum(); };
  layer.forward(x);
  const Mat analytic = layer.backward(r);
  return gradientError(analytic, numericalGradient(loss, x));
}
}  // namespace

TEST(ReLU, ValuesAndGradientAwayFromTheKink) {
  std::mt19937_64 rng(10);
  Mat x = randn(4, 5, rng);
  // Keep every entry at least 0.05 from 0 so the central difference never straddles it.
  x = x.unaryExpr([](double v) { return v >= 0 ? v + 0.05 : v - 0.05; });
  ReLU<double> relu;
  EXPECT_EQ(relu.forward(x), x.cwiseMax(0.0));
  EXPECT_LT(inputGradientError(relu, x, rng), kTol);
}

TEST(Tanh, ValuesAndGradient) {
  std::mt19937_64 rng(11);
  Mat x = randn(4, 5, rng, 1.5);
  Tanh<double> t;
  EXPECT_LT((t.forward(x) - Mat(x.array().tanh())).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(inputGradientError(t, x, rng), kTol);
}

TEST(Identity, ValuesAndGradient) {
  std::mt19937_64 rng(12);
  Mat x = randn(4, 5, rng);
  Identity<double> id;
  EXPECT_EQ(id.forward(x), x);
  EXPECT_LT(inputGradientError(id, x, rng), kTol);
}

TEST(Softplus, ValuesAndGradient) {
  std::mt19937_64 rng(13);
  Mat x = randn(4, 5, rng, 3.0);
  Softplus<double> sp;
  const Mat naive = (1.0 + x.array().exp()).log();
  EXPECT_LT((sp.forward(x) - naive).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT(inputGradientError(sp, x, rng), kTol);
}

TEST(Softplus, StableForLargeMagnitudes) {
  Softplus<float> sp;
  Matrix<float> x(4, 1);
  x << 100.f, -100.f, 1000.f, -30.f;
  const Matrix<float> y = sp.forward(x);
  EXPECT_FLOAT_EQ(y(0), 100.f);     // exp(100) overflows float
  EXPECT_GT(y(1), 0.f);             // exp(-100) underflows, log1p keeps 3.7e-44
  EXPECT_FLOAT_EQ(y(2), 1000.f);
  EXPECT_NEAR(y(3), std::exp(-30.f), 1e-18f);
  const Matrix<float> g = sp.backward(Matrix<float>::Ones(4, 1));
  EXPECT_FLOAT_EQ(g(0), 1.f);
  EXPECT_TRUE(std::isfinite(g(1)));
  EXPECT_GE(g(1), 0.f);
  EXPECT_NEAR(g(3), std::exp(-30.f), 1e-18f);
}

TEST(Softmax, ColumnsAreDistributionsAndStable) {
  Softmax<double> sm;
  Mat x(3, 2);
  x << 1000, 1, 1001, 2, 1002, 3;  // naive exp(1000) would overflow
  const Mat y = sm.forward(x);
  ASSERT_TRUE(y.allFinite());
  for (Index j = 0; j < 2; ++j) EXPECT_NEAR(y.col(j).sum(), 1.0, 1e-15);
  // Shift invariance: both columns have the same pattern 0,1,2 up to a constant.
  EXPECT_LT((y.col(0) - y.col(1)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(y(2, 0) / y(1, 0), std::exp(1.0), 1e-12);
}

TEST(Softmax, JacobianVectorProductGradient) {
  std::mt19937_64 rng(14);
  Mat x = randn(4, 5, rng, 2.0);
  Softmax<double> sm;
  EXPECT_LT(inputGradientError(sm, x, rng), kTol);
}

TEST(Activations, ShapeErrorsThrow) {
  ReLU<double> relu;
  Tanh<double> t;
  Softplus<double> sp;
  Identity<double> id;
  Softmax<double> sm;
  const Mat x = Mat::Ones(3, 4), bad = Mat::Ones(3, 5);
  relu.forward(x);
  t.forward(x);
  sp.forward(x);
  id.forward(x);
  sm.forward(x);
  EXPECT_THROW(relu.backward(bad), std::invalid_argument);
  EXPECT_THROW(t.backward(bad), std::invalid_argument);
  EXPECT_THROW(sp.backward(bad), std::invalid_argument);
  EXPECT_THROW(id.backward(bad), std::invalid_argument);
  EXPECT_THROW(sm.backward(bad), std::invalid_argument);
  EXPECT_THROW(sm.forward(Mat(0, 3)), std::invalid_argument);
}
