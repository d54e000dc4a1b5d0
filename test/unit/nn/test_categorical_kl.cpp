#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "cemrl/nn/categorical_kl.h"
#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/random.h"

using namespace cemrl::nn;
using Mat = Matrix<double>;
using Row = RowVector<double>;

// Central differences, h = 1e-6, double; bound on max |a - n| / max(1, |n|).
constexpr double kTol = 1e-6;

TEST(CategoricalKl, Values) {
  Mat q(3, 3);
  q << 1.0 / 3, 1.0, 0.5,  //
      1.0 / 3, 0.0, 0.5,   //
      1.0 / 3, 0.0, 0.0;
  CategoricalKl<double> kl;
  const Row k = kl.forward(q);
  EXPECT_NEAR(k(0), 0.0, 1e-15);                           // uniform
  EXPECT_NEAR(k(1), std::log(3.0), 1e-15);                 // one-hot: the maximum, log K
  EXPECT_NEAR(k(2), std::log(3.0) - std::log(2.0), 1e-15);  // zeros contribute 0
}

TEST(CategoricalKl, FiniteGradientAtZeroProbability) {
  Matrix<float> q(2, 1);
  q << 1.f, 0.f;
  CategoricalKl<float> kl;
  kl.forward(q);
  const Matrix<float> g = kl.backward(RowVector<float>::Ones(1));
  EXPECT_TRUE(g.allFinite());
  EXPECT_FLOAT_EQ(g(0), 1.f);
  EXPECT_LT(g(1), -80.f);  // log of the smallest normal float, about -87
}

TEST(CategoricalKl, GradientCheck) {
  std::mt19937_64 rng(90);
  Mat q(4, 5);
  fillUniform(q, rng, 0.05, 1.0);
  q = q.array().rowwise() / q.colwise().sum().array();  // columns are distributions
  Row r(5);
  fillNormal(r, rng);
  CategoricalKl<double> kl;
  // q is treated as free (the simplex constraint is the softmax's job upstream).
  auto loss = [&] { return kl.forward(q).dot(r); };
  loss();
  const Mat analytic = kl.backward(r);
  EXPECT_LT(gradientError(analytic, numericalGradient(loss, q)), kTol);
}

TEST(CategoricalKl, ShapeErrorsThrow) {
  CategoricalKl<double> kl;
  EXPECT_THROW(kl.forward(Mat(0, 2)), std::invalid_argument);
  kl.forward(Mat::Constant(2, 3, 0.5));
  EXPECT_THROW(kl.backward(Row::Ones(2)), std::invalid_argument);
}
