#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cemrl/nn/adam.h"

using namespace cemrl::nn;

namespace {
template <typename S>
Param<S> viewOf(Matrix<S>& value, Matrix<S>& grad) {
  return {value.data(), grad.data(), value.rows(), value.cols()};
}
}  // namespace

TEST(Adam, FirstStepMatchesHandComputation) {
  Matrix<double> w(2, 1), g(2, 1);
  w << 1.0, -2.0;
  g << 0.5, -4.0;
  const double lr = 0.1, b1 = 0.9, b2 = 0.999, eps = 1e-8;
  Adam<double> adam({viewOf(w, g)}, lr, b1, b2, eps);
  adam.step();
  // m = 0.1 g, v = 0.001 g^2; m_hat = g, v_hat = g^2 -> step = lr * g / (|g| + eps).
  for (int i = 0; i < 2; ++i) {
    const double m = (1 - b1) * (i == 0 ? 0.5 : -4.0), v = (1 - b2) * std::pow(i == 0 ? 0.5 : -4.0, 2);
    const double expected = (i == 0 ? 1.0 : -2.0) - lr * (m / (1 - b1)) / (std::sqrt(v / (1 - b2)) + eps);
    EXPECT_NEAR(w(i), expected, 1e-15);
  }
  EXPECT_NEAR(w(0), 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-15);  // about 0.9
  EXPECT_NEAR(w(1), -2.0 + 0.1 * 4.0 / (4.0 + 1e-8), 1e-15);  // about -1.9
  EXPECT_EQ(adam.stepCount(), 1);
  EXPECT_NEAR(adam.firstMoments()[0](1), -0.4, 1e-15);
  EXPECT_NEAR(adam.secondMoments()[0](1), 0.016, 1e-15);
}

TEST(Adam, SecondStepUsesBiasCorrection) {
  Matrix<double> w(1, 1), g(1, 1);
  w << 0.0;
  Adam<double> adam({viewOf(w, g)}, 0.01);
  g << 1.0;
  adam.step();
  g << 3.0;
  adam.step();
  const double m = 0.9 * 0.1 * 1.0 + 0.1 * 3.0;
  const double v = 0.999 * 0.001 * 1.0 + 0.001 * 9.0;
  const double step2 = 0.01 * (m / (1 - 0.81)) / (std::sqrt(v / (1 - 0.999 * 0.999)) + 1e-8);
  EXPECT_NEAR(w(0), -0.01 * 1.0 / (1.0 + 1e-8) - step2, 1e-14);
}

TEST(Adam, MinimisesAQuadratic) {
  // f(w) = 0.5 * sum_i c_i (w_i - t_i)^2 with an ill-conditioned c, in float.
  Matrix<float> w = Matrix<float>::Zero(3, 2), g(3, 2), t(3, 2), c(3, 2);
  t << 1, -2, 3, 0.5, -1, 4;
  c << 1, 10, 100, 0.1, 5, 50;
  Adam<float> adam({viewOf(w, g)}, 0.05);
  const float f0 = 0.5f * (c.array() * (w - t).array().square()).sum();
  for (int k = 0; k < 3000; ++k) {
    g = c.array() * (w - t).array();
    adam.step();
  }
  const float f1 = 0.5f * (c.array() * (w - t).array().square()).sum();
  EXPECT_LT(f1, 1e-4f * f0);
  EXPECT_LT((w - t).cwiseAbs().maxCoeff(), 2e-2f);
}

TEST(Adam, ZeroGradAndStateRoundTrip) {
  Matrix<float> w = Matrix<float>::Ones(2, 2), g = Matrix<float>::Ones(2, 2);
  Adam<float> adam({viewOf(w, g)}, 1e-3);
  adam.step();
  adam.step();
  // A fresh optimiser restored from the state must continue identically.
  Matrix<float> w2 = w, g2 = g;
  Adam<float> restored({viewOf(w2, g2)}, 1e-3);
  restored.setState(adam.stepCount(), adam.firstMoments(), adam.secondMoments());
  adam.step();
  restored.step();
  EXPECT_EQ(w, w2);
  adam.zeroGrad();
  EXPECT_EQ(g.cwiseAbs().maxCoeff(), 0.f);
  std::vector<Matrix<float>> wrong{Matrix<float>::Zero(3, 2)};
  EXPECT_THROW(restored.setState(1, wrong, wrong), std::invalid_argument);
  EXPECT_THROW(restored.setState(1, {}, {}), std::invalid_argument);
}
