// LayerNorm without parameters: values against a direct recomputation, the invariances
// that make it useful, its backward against finite differences, and bad shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/layer_norm.h"
#include "cemrl/nn/random.h"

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

TEST(LayerNorm, EachColumnCentredAndScaled) {
  std::mt19937_64 rng(30);
  const Mat x = randn(7, 5, rng, 3.0);
  LayerNorm<double> ln;
  const Mat y = ln.forward(x);
  for (Index j = 0; j < x.cols(); ++j) {
    const double mean = x.col(j).mean();
    const double var = (x.col(j).array() - mean).square().mean();
    for (Index i = 0; i < x.rows(); ++i)
      EXPECT_NEAR(y(i, j), (x(i, j) - mean) / std::sqrt(var + LayerNorm<double>::kEpsilon), 1e-12);
    EXPECT_NEAR(y.col(j).mean(), 0.0, 1e-12);
    EXPECT_NEAR(y.col(j).squaredNorm() / 7.0, var / (var + LayerNorm<double>::kEpsilon), 1e-12);
  }
}

TEST(LayerNorm, IgnoresShiftAndScaleOfASample) {
  std::mt19937_64 rng(31);
  const Mat x = randn(6, 4, rng);
  Mat moved = x;
  moved.col(1) = 50.0 * x.col(1).array() + 3.0;  // large: eps matters less, not more
  moved.col(2).array() -= 1e3;
  LayerNorm<double> a, b;
  const Mat ya = a.forward(x), yb = b.forward(moved);
  EXPECT_LT((ya.col(0) - yb.col(0)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ya.col(1) - yb.col(1)).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((ya.col(2) - yb.col(2)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LayerNorm, GradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(32);
  for (double scale : {0.01, 1.0, 20.0}) {  // near eps, ordinary, large
    SCOPED_TRACE(scale);
    Mat x = randn(5, 4, rng, scale);
    const Mat r = randn(5, 4, rng);
    LayerNorm<double> ln;
    auto loss = [&] { return (ln.forward(x).array() * r.array()).sum(); };
    ln.forward(x);
    const Mat analytic = ln.backward(r);
    const Mat numeric = numericalGradient(loss, x);
    EXPECT_LT(gradientError(analytic, numeric), kTol);
    EXPECT_GT(numeric.cwiseAbs().maxCoeff(), 1e-3);
    // Each column's gradient sums to zero: the output ignores a shift of the input.
    EXPECT_LT(analytic.colwise().sum().cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(LayerNorm, BackwardIntoACallersBufferGivesTheSameGradient) {
  std::mt19937_64 rng(33);
  const Mat x = randn(6, 3, rng), dy = randn(6, 3, rng);
  LayerNorm<double> ln;
  ln.forward(x);
  Mat mine;
  ln.backwardInto(dy, mine);
  EXPECT_EQ(mine, ln.backward(dy));
}

TEST(LayerNorm, BadShapesThrow) {
  LayerNorm<double> ln;
  EXPECT_THROW(ln.forward(Mat::Zero(0, 3)), std::invalid_argument);
  ln.forward(Mat::Ones(4, 3));  // a constant sample: all zeros, no NaN
  EXPECT_EQ(ln.output(), Mat::Zero(4, 3));
  EXPECT_THROW(ln.backward(Mat::Zero(4, 2)), std::invalid_argument);
  try {
    ln.backward(Mat::Zero(3, 3));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LayerNorm"), std::string::npos) << e.what();
  }
}
