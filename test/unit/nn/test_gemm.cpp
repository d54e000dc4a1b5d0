#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "cemrl/nn/gemm.h"
#include "cemrl/nn/random.h"

using namespace cemrl::nn;

namespace {
template <typename S>
Matrix<S> randn(Index r, Index c, std::mt19937_64& rng) {
  Matrix<S> m(r, c);
  fillNormal(m, rng);
  return m;
}

// All four transpose combinations, assign and accumulate, against Eigen's product.
template <typename S>
void checkAgainstEigen(Index m, Index n, Index k, double tol) {
  std::mt19937_64 rng(m * 1000003 + n * 1009 + k);
  for (int ta = 0; ta < 2; ++ta)
    for (int tb = 0; tb < 2; ++tb) {
      const Matrix<S> a = ta ? randn<S>(k, m, rng) : randn<S>(m, k, rng);
      const Matrix<S> b = tb ? randn<S>(n, k, rng) : randn<S>(k, n, rng);
      const Matrix<S> opa = ta ? Matrix<S>(a.transpose()) : a;
      const Matrix<S> opb = tb ? Matrix<S>(b.transpose()) : b;
      const Matrix<S> expected = opa * opb;
      Matrix<S> c = randn<S>(m, n, rng);
      const Matrix<S> c0 = c;
      gemm<S>(c, a, ta, b, tb, true);
      const double scale = 1.0 + expected.cwiseAbs().maxCoeff();
      EXPECT_LT((c - c0 - expected).cwiseAbs().maxCoeff() / scale, tol)
          << m << "x" << n << "x" << k << " ta " << ta << " tb " << tb;
      gemm<S>(c, a, ta, b, tb, false);
      EXPECT_LT((c - expected).cwiseAbs().maxCoeff() / scale, tol)
          << m << "x" << n << "x" << k << " ta " << ta << " tb " << tb;
    }
}
}  // namespace

TEST(Gemm, MatchesEigenSmallAndVector) {
  checkAgainstEigen<double>(3, 4, 5, 1e-14);
  checkAgainstEigen<double>(7, 1, 9, 1e-14);
  checkAgainstEigen<double>(1, 7, 9, 1e-14);
}

TEST(Gemm, MatchesEigenLargeDouble) {
  checkAgainstEigen<double>(300, 256, 300, 1e-13);
  checkAgainstEigen<double>(47, 2560, 470, 1e-13);
}

TEST(Gemm, MatchesEigenLargeFloat) {
  checkAgainstEigen<float>(300, 256, 23, 1e-5);
  checkAgainstEigen<float>(513, 300, 700, 1e-5);  // more than one block in every direction
}

TEST(Gemm, BlocksWithOuterStride) {
  std::mt19937_64 rng(1);
  const Matrix<double> big = randn<double>(60, 80, rng);
  const Matrix<double> w = randn<double>(30, 40, rng);
  Matrix<double> c(30, 50);
  gemm<double>(c, w, false, big.block(5, 10, 40, 50), false, false);
  const Matrix<double> expected = w * big.block(5, 10, 40, 50);
  EXPECT_LT((c - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Gemm, ShapeErrorsThrow) {
  Matrix<double> c(3, 4);
  EXPECT_THROW(gemm<double>(c, Matrix<double>::Ones(3, 5), false, Matrix<double>::Ones(4, 4), false, false),
               std::invalid_argument);
  EXPECT_THROW(gemm<double>(c, Matrix<double>::Ones(3, 5), false, Matrix<double>::Ones(5, 5), false, false),
               std::invalid_argument);
}
