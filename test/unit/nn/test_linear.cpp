#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/linear.h"
#include "cemrl/nn/random.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;

namespace {
// Gradient checks: central differences, h = 1e-6, in double;
// bound on max |analytic - numeric| / max(1, |numeric|).
constexpr double kTol = 1e-6;

Mat randn(Index r, Index c, std::mt19937_64& rng) {
  Mat m(r, c);
  fillNormal(m, rng);
  return m;
}
}  // namespace

TEST(Linear, ForwardMatchesFormula) {
  std::mt19937_64 rng(1);
  Linear<double> l(3, 2);
  l.initWeightsUniform(rng, 1.0);
  l.initBiasUniform(rng, 1.0);
  Mat x = randn(3, 4, rng);
  Mat expected = l.weight() * x;
  expected.colwise() += l.bias();
  EXPECT_LT((l.forward(x) - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Linear, GradientCheckInputWeightsBias) {
  std::mt19937_64 rng(2);
  Linear<double> l(5, 4);
  l.initWeightsUniform(rng, 0.7);
  l.initBiasUniform(rng, 0.5);
  Mat x = randn(5, 3, rng);
  const Mat r = randn(4, 3, rng);  // L = sum(r .* y), so dL/dy = r
  auto loss = [&] { return (l.forward(x).array() * r.array()).sum(); };

  l.forward(x);
  l.zeroGrad();
  const Mat dx = l.backward(r);
  const Mat dw = l.weightGrad();
  const Mat db = l.biasGrad();

  EXPECT_LT(gradientError(dx, numericalGradient(loss, x)), kTol);
  EXPECT_LT(gradientError(dw, numericalGradient(loss, l.weight())), kTol);
  EXPECT_LT(gradientError(db, numericalGradient(loss, l.bias())), kTol);
}

TEST(Linear, GradientsAccumulateUntilZeroGrad) {
  std::mt19937_64 rng(3);
  Linear<double> l(2, 3);
  l.initWeightsUniform(rng, 1.0);
  Mat x = randn(2, 4, rng), dy = randn(3, 4, rng);
  l.forward(x);
  l.backward(dy);
  const Mat once = l.weightGrad();
  const Mat once_b = l.biasGrad();
  l.backward(dy);
  EXPECT_LT((l.weightGrad() - 2.0 * once).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((l.biasGrad() - 2.0 * once_b).cwiseAbs().maxCoeff(), 1e-12);
  l.zeroGrad();
  EXPECT_EQ(l.weightGrad().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(l.biasGrad().cwiseAbs().maxCoeff(), 0.0);
}

TEST(Linear, SkippingInputGradientStillGivesParameterGradients) {
  std::mt19937_64 rng(4);
  Linear<double> a(3, 2), b(3, 2);
  a.initWeightsUniform(rng, 1.0);
  b.weight() = a.weight();
  Mat x = randn(3, 5, rng), dy = randn(2, 5, rng);
  a.forward(x);
  b.forward(x);
  a.backward(dy, true);
  b.backward(dy, false);
  EXPECT_EQ(a.weightGrad(), b.weightGrad());
  EXPECT_EQ(a.biasGrad(), b.biasGrad());
}

TEST(Linear, ParamsViewAliasesTheLayer) {
  Linear<float> l(3, 2);
  auto ps = l.params();
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[0].rows, 2);
  EXPECT_EQ(ps[0].cols, 3);
  EXPECT_EQ(ps[1].rows, 2);
  EXPECT_EQ(ps[1].cols, 1);
  ps[0].valueMap()(1, 2) = 5.f;
  ps[1].valueMap()(0, 0) = -1.f;
  EXPECT_EQ(l.weight()(1, 2), 5.f);
  EXPECT_EQ(l.bias()(0), -1.f);
  EXPECT_EQ(ps[0].grad, l.weightGrad().data());
}

TEST(Linear, AcceptsBlocksOfABiggerMatrix) {
  std::mt19937_64 rng(5);
  Linear<double> l(2, 2);
  l.initWeightsUniform(rng, 1.0);
  Mat big = randn(4, 6, rng);
  const Mat copy = big.block(1, 2, 2, 3);
  const Mat y1 = l.forward(big.block(1, 2, 2, 3));
  const Mat y2 = l.forward(copy);
  EXPECT_EQ(y1, y2);
}

TEST(Linear, ShapeErrorsThrowAndNameTheLayer) {
  Linear<double> l(3, 2);
  Mat x(4, 5);
  x.setZero();
  try {
    l.forward(x);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("Linear"), std::string::npos) << msg;
    EXPECT_NE(msg.find("4 x 5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("3 x B"), std::string::npos) << msg;
  }
  l.forward(Mat::Zero(3, 5));
  EXPECT_THROW(l.backward(Mat::Zero(2, 4)), std::invalid_argument);  // wrong batch
  EXPECT_THROW(l.backward(Mat::Zero(3, 5)), std::invalid_argument);  // wrong width
  EXPECT_THROW(Linear<double>(0, 3), std::invalid_argument);
}

// What an Mlp's hidden layers use: no copy of the input, the ReLU in the bias's pass.
// The same bits as forward, a ReLU after it and backward.
TEST(Linear, UncachedForwardWithReluGivesTheSameBits) {
  std::mt19937_64 rng(6);
  Linear<float> a(37, 45);
  a.initWeightsUniform(rng, 0.3f);
  a.initBiasUniform(rng, 0.3f);
  Linear<float> b = a;
  Matrix<float> x(37, 29), dy(45, 29);
  fillNormal(x, rng);
  fillNormal(dy, rng);
  Matrix<float> relu_a, relu_b;
  const Matrix<float> ya = a.forward(x, &relu_a);
  const Matrix<float> yb = b.forwardUncached(x, &relu_b);
  EXPECT_EQ(ya, yb);
  EXPECT_EQ(relu_a, Matrix<float>(ya.cwiseMax(0.0f)));
  EXPECT_EQ(relu_a, relu_b);
  EXPECT_GT((ya.array() < 0.0f).count(), 0);  // the ReLU had something to clip
  EXPECT_GT((ya.array() > 0.0f).count(), 0);
  const Matrix<float> dxa = a.backward(dy);
  const Matrix<float> dxb = b.backwardWithInput(dy, x);
  EXPECT_EQ(dxa, dxb);
  EXPECT_EQ(a.weightGrad(), b.weightGrad());
  EXPECT_EQ(a.biasGrad(), b.biasGrad());
}

TEST(Linear, UncachedForwardNeedsItsInputBackAndAnInputOfItsOwn) {
  std::mt19937_64 rng(7);
  Linear<double> l(4, 4);
  l.initWeightsUniform(rng, 1.0);
  const Mat x = randn(4, 3, rng);
  l.forwardUncached(x);
  try {
    l.backward(Mat::Zero(4, 3));
    FAIL() << "backward ran on an input it never kept";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("backwardWithInput"), std::string::npos) << e.what();
  }
  EXPECT_THROW(l.backwardWithInput(Mat::Zero(4, 3), Mat::Zero(4, 2)), std::invalid_argument);
  EXPECT_NO_THROW(l.backwardWithInput(Mat::Zero(4, 3), x));
  // Read in place, the layer's own output would be overwritten while it is multiplied.
  Mat relu;
  l.forwardUncached(x, &relu);
  EXPECT_THROW(l.forwardUncached(l.output()), std::invalid_argument);
  EXPECT_THROW(l.forwardUncached(relu, &relu), std::invalid_argument);
  // forward keeps a copy first, so its own output is a valid input there.
  Mat expected = l.weight() * l.output();
  expected.colwise() += l.bias();
  EXPECT_LT((l.forward(l.output()) - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NO_THROW(l.backward(Mat::Zero(4, 3)));
}
