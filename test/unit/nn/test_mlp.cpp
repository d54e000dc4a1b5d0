#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/mlp.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/relu.h"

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
}  // namespace

TEST(Mlp, GradientCheckInputAndEveryParameter) {
  std::mt19937_64 rng(20);
  Mlp<double> net({4, 7, 6, 3}, rng);
  // Larger last-layer weights than the 3e-3 init so its gradients are not tiny.
  net.layers().back().initWeightsUniform(rng, 0.5);
  Mat x = randn(4, 5, rng);
  const Mat r = randn(3, 5, rng);
  auto loss = [&] { return (net.forward(x).array() * r.array()).sum(); };

  // Central differences straddling a ReLU kink would be wrong: make sure no hidden
  // pre-activation is within 1e-4 of 0 (h = 1e-6 moves them by far less).
  net.forward(x);
  for (std::size_t i = 0; i + 1 < net.layers().size(); ++i)
    ASSERT_GT(net.layers()[i].output().cwiseAbs().minCoeff(), 1e-4);

  net.zeroGrad();
  const Mat dx = net.backward(r);
  EXPECT_LT(gradientError(dx, numericalGradient(loss, x)), kTol);
  auto params = net.params();
  ASSERT_EQ(params.size(), 6u);
  for (std::size_t k = 0; k < params.size(); ++k) {
    const Mat analytic = params[k].gradMap();
    EXPECT_LT(gradientError(analytic, numericalGradient(loss, params[k].valueMap())), kTol)
        << "parameter " << k;
  }
}

// The hidden ReLUs run inside the Linears (no copies between layers):
// the bits of the layer-by-layer composition, forward and backward, so that the shipped
// models act as they were trained.
TEST(Mlp, FusedHiddenLayersGiveTheLayerByLayerBits) {
  std::mt19937_64 rng(27);
  Mlp<float> net({23, 64, 48, 6}, rng);
  net.layers().back().initWeightsUniform(rng, 0.5f);
  std::vector<Linear<float>> layers = net.layers();
  std::vector<ReLU<float>> relus(2);
  Matrix<float> x(23, 40), dy(6, 40);
  fillNormal(x, rng);
  fillNormal(dy, rng);
  const Matrix<float>* h = &layers[0].forward(x);
  for (std::size_t i = 0; i < 2; ++i) h = &layers[i + 1].forward(relus[i].forward(*h));
  EXPECT_EQ(net.forward(x), *h);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(net.activationInput(i), layers[i].output());
  net.zeroGrad();
  const Matrix<float> dx = net.backward(dy);
  const Matrix<float>* g = &layers[2].backward(dy);
  for (std::size_t i = 2; i-- > 0;) g = &layers[i].backward(relus[i].backward(*g));
  EXPECT_EQ(dx, *g);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(net.layers()[i].weightGrad(), layers[i].weightGrad()) << "layer " << i;
    EXPECT_EQ(net.layers()[i].biasGrad(), layers[i].biasGrad()) << "layer " << i;
  }
}

TEST(Mlp, SingleLinearLayerWorks) {
  std::mt19937_64 rng(21);
  Mlp<double> net({3, 2}, rng);
  Mat x = randn(3, 4, rng);
  const Mat r = randn(2, 4, rng);
  auto loss = [&] { return (net.forward(x).array() * r.array()).sum(); };
  net.forward(x);
  const Mat dx = net.backward(r);
  EXPECT_LT(gradientError(dx, numericalGradient(loss, x)), kTol);
}

TEST(Mlp, SkippingInputGradientKeepsParameterGradients) {
  std::mt19937_64 rng(22), rng2(22);
  Mlp<double> a({3, 5, 2}, rng), b({3, 5, 2}, rng2);
  Mat x = randn(3, 4, rng), dy = randn(2, 4, rng);
  a.forward(x);
  b.forward(x);
  a.backward(dy, true);
  b.backward(dy, false);
  auto pa = a.params(), pb = b.params();
  for (std::size_t k = 0; k < pa.size(); ++k) EXPECT_EQ(Mat(pa[k].gradMap()), Mat(pb[k].gradMap()));
}

TEST(Mlp, RlkitInitialisation) {
  std::mt19937_64 rng(23);
  Mlp<double> net({50, 300, 300, 6}, rng);
  const auto& l = net.layers();
  for (int i = 0; i < 2; ++i) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(l[i].inFeatures()));
    EXPECT_LE(l[i].weight().cwiseAbs().maxCoeff(), bound);
    EXPECT_GT(l[i].weight().cwiseAbs().maxCoeff(), 0.95 * bound);  // fills the range
    EXPECT_NEAR(l[i].weight().mean(), 0.0, 0.05 * bound);
    EXPECT_TRUE((l[i].bias().array() == 0.1).all());
  }
  EXPECT_LE(l[2].weight().cwiseAbs().maxCoeff(), 3e-3);
  EXPECT_GT(l[2].weight().cwiseAbs().maxCoeff(), 2.5e-3);
  EXPECT_LE(l[2].bias().cwiseAbs().maxCoeff(), 3e-3);
  EXPECT_GT(l[2].bias().cwiseAbs().maxCoeff(), 0.0);
}

TEST(Mlp, SameSeedSameWeightsOtherSeedOtherWeights) {
  std::mt19937_64 a(7), b(7), c(8);
  Mlp<float> na({5, 8, 3}, a), nb({5, 8, 3}, b), nc({5, 8, 3}, c);
  auto pa = na.params(), pb = nb.params(), pc = nc.params();
  bool any_diff = false;
  for (std::size_t k = 0; k < pa.size(); ++k) {
    EXPECT_EQ(Matrix<float>(pa[k].valueMap()), Matrix<float>(pb[k].valueMap()));
    if (k != 1 && Matrix<float>(pa[k].valueMap()) != Matrix<float>(pc[k].valueMap())) any_diff = true;
  }
  EXPECT_TRUE(any_diff);
  // Pinned value: the draw itself must not change silently (checkpoint compatibility).
  std::mt19937_64 d(7);
  const double u = uniform(d, -1.0 / std::sqrt(5.0), 1.0 / std::sqrt(5.0));
  EXPECT_FLOAT_EQ(na.layers()[0].weight()(0, 0), static_cast<float>(u));
}

TEST(Mlp, CopyIsIndependent) {
  std::mt19937_64 rng(24);
  Mlp<double> net({3, 4, 2}, rng);
  Mlp<double> target = net;
  target.layers()[0].weight()(0, 0) += 1.0;
  EXPECT_NE(net.layers()[0].weight()(0, 0), target.layers()[0].weight()(0, 0));
  EXPECT_NE(net.params()[0].value, target.params()[0].value);
}

TEST(Mlp, ShapeErrorsThrow) {
  std::mt19937_64 rng(25);
  EXPECT_THROW(Mlp<double>({3}, rng), std::invalid_argument);
  EXPECT_THROW(Mlp<double>({3, 0, 2}, rng), std::invalid_argument);
  Mlp<double> net({3, 4, 2}, rng);
  try {
    net.forward(Mat::Zero(2, 5));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Mlp"), std::string::npos) << e.what();
  }
  net.forward(Mat::Zero(3, 5));
  EXPECT_THROW(net.backward(Mat::Zero(2, 4)), std::invalid_argument);
  EXPECT_THROW(net.backward(Mat::Zero(3, 5)), std::invalid_argument);
}
