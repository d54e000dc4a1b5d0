#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <type_traits>

#include "cemrl/nn/gemm.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/sgemm_blocked.h"

using namespace cemrl::nn;

namespace {
template <typename S>
Matrix<S> randn(Index r, Index c, std::mt19937_64& rng) {
  Matrix<S> m(r, c);
  fillNormal(m, rng);
  return m;
}

// gemm, or our float kernel called directly (gemm routes small products to Eigen).
template <typename S>
void product(bool direct, Matrix<S>& c, const Matrix<S>& a, bool ta, const Matrix<S>& b,
             bool tb, bool accumulate) {
  if constexpr (std::is_same_v<S, float>) {
    if (direct) {
      sgemmBlocked(c.rows(), c.cols(), ta ? a.rows() : a.cols(), a.data(), a.outerStride(), ta,
                   b.data(), b.outerStride(), tb, c.data(), c.outerStride(), accumulate);
      return;
    }
  }
  gemm<S>(c, a, ta, b, tb, accumulate);
}

// All four transpose combinations, assign and accumulate, against Eigen's product.
template <typename S>
void checkAgainstEigen(Index m, Index n, Index k, double tol, bool direct = false) {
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
      product<S>(direct, c, a, ta, b, tb, true);
      const double scale = 1.0 + expected.cwiseAbs().maxCoeff();
      EXPECT_LT((c - c0 - expected).cwiseAbs().maxCoeff() / scale, tol)
          << m << "x" << n << "x" << k << " ta " << ta << " tb " << tb;
      product<S>(direct, c, a, ta, b, tb, false);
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

// Our float kernel (when built), called directly: tiles of 32 x 12 (AVX-512) or 16 x 6
// (AVX2), blocks of 256 deep, 128 rows, 2040 columns; every edge below is off a
// multiple, and each side of every block limit. With AVX2, A is read in place (partial
// tiles masked) below 1024 columns and packed from there: both run here.
TEST(Gemm, FloatKernelEdgesMatchEigen) {
  if (!haveSgemmKernel()) GTEST_SKIP() << "this build has no float kernel of ours";
  for (Index m : {2, 7, 8, 9, 15, 16, 17, 31, 32, 33, 127, 129})
    for (Index n : {2, 5, 6, 7, 11, 12, 13, 25})
      for (Index k : {1, 7, 255, 257}) checkAgainstEigen<float>(m, n, k, 1e-5, true);
  for (Index m : {9, 17, 129})
    for (Index k : {7, 257}) checkAgainstEigen<float>(m, 1031, k, 1e-5, true);
  checkAgainstEigen<float>(40, 2053, 30, 1e-5, true);  // past one B block of columns
}

// gemm takes our kernel only where it is faster, and gives Eigen's result either way.
TEST(Gemm, FloatRoutingKeepsResults) {
  for (Index n : {1, 10, 32, 64, 256}) checkAgainstEigen<float>(200, n, 47, 1e-5);
  checkAgainstEigen<float>(6, 300, 200, 1e-5);
}

TEST(Gemm, FloatBlocksWithOuterStrideAndAccumulate) {
  std::mt19937_64 rng(2);
  const Matrix<float> big = randn<float>(70, 300, rng);
  const Matrix<float> wide = randn<float>(80, 90, rng);
  for (bool ta : {false, true}) {
    // op(A) 45 x 60 and B 60 x 250, both blocks of bigger matrices (outer strides 80, 70).
    const auto a = ta ? wide.block(2, 3, 60, 45) : wide.block(2, 3, 45, 60);
    Matrix<float> c = randn<float>(45, 250, rng);
    const Matrix<float> before = c;
    gemm<float>(c, a, ta, big.block(5, 10, 60, 250), false, true);
    const Matrix<float> opa = ta ? Matrix<float>(a.transpose()) : Matrix<float>(a);
    const Matrix<float> expected = before + opa * big.block(5, 10, 60, 250);
    EXPECT_LT((c - expected).cwiseAbs().maxCoeff(), 1e-4) << "ta " << ta;
  }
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

TEST(Gemm, ColumnsAsInTheirWindowsProduct) {
  // A window's new columns computed alone must carry the bits they have in the product
  // of the whole window (a belief tick encodes only its new transition). Depths past one
  // of our kernel's blocks (256) included, where a matrix-vector product sums otherwise.
  std::mt19937_64 rng(21);
  for (Index k : {47, 200, 300, 470}) {
    for (Index window : {2, 10, 32}) {
      const Matrix<float> a = randn<float>(200, k, rng), b = randn<float>(k, window, rng);
      Matrix<float> whole(200, window);
      gemm<float>(whole, a, false, b, false, false);
      for (Index n : {Index(1), window / 2}) {
        Matrix<float> part(200, n);
        gemmColumnsAsIn<float>(part, a, b.rightCols(n), window);
        if (haveSgemmKernel()) {
          EXPECT_TRUE(part == whole.rightCols(n)) << "k " << k << ", window " << window;
        } else {
          EXPECT_TRUE(part.isApprox(whole.rightCols(n), 1e-5f)) << "k " << k;
        }
      }
    }
  }
  // Narrow products stay on Eigen's kernel, as gemm routes them; doubles too.
  const Matrix<double> a = randn<double>(6, 30, rng), b = randn<double>(30, 4, rng);
  Matrix<double> whole(6, 4), part(6, 1);
  gemm<double>(whole, a, false, b, false, false);
  gemmColumnsAsIn<double>(part, a, b.rightCols(1), 4);
  EXPECT_TRUE(part.isApprox(whole.rightCols(1), 1e-12));
  Matrix<float> wrong(5, 1);
  const Matrix<float> w = randn<float>(200, 47, rng), x = randn<float>(47, 1, rng);
  EXPECT_THROW(gemmColumnsAsIn<float>(wrong, w, x, 10), std::invalid_argument);
}
