#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cemrl/nn/random.h"
#include "cemrl/nn/sgemm_avx512_kernel.h"
#include "cemrl/nn/sgemm_blocked.h"

// The AVX-512 kernel's tiles, tails, masks and blocking, run on lanes emulated in plain
// C++ with the instructions' semantics, so that they run on AVX2 machines too: an AVX-512
// build uses this very template with the intrinsics (sgemm_blocked.cpp). On an AVX-512
// machine the last test checks the intrinsics against the emulation, bit for bit.

#if defined(__AVX2__) && defined(__FMA__)

using namespace cemrl::nn;
using sgemm::Mask16;

namespace {

struct EmulatedLanes {
  struct Vec {
    float v[16];
  };
  static Vec zero() { return Vec{}; }
  static Vec load(const float* p) {
    Vec r;
    for (int i = 0; i < 16; ++i) r.v[i] = p[i];
    return r;
  }
  // As _mm512_maskz_loadu_ps: masked-off lanes are zero and their memory is not read
  // (a read past the matrix shows under AddressSanitizer).
  static Vec loadMasked(Mask16 m, const float* p) {
    Vec r{};
    for (int i = 0; i < 16; ++i)
      if ((m >> i) & 1u) r.v[i] = p[i];
    return r;
  }
  static void store(float* p, const Vec& v) {
    for (int i = 0; i < 16; ++i) p[i] = v.v[i];
  }
  static void storeMasked(float* p, Mask16 m, const Vec& v) {
    for (int i = 0; i < 16; ++i)
      if ((m >> i) & 1u) p[i] = v.v[i];
  }
  static Vec broadcast(float x) {
    Vec r;
    for (float& e : r.v) e = x;
    return r;
  }
  static Vec fmadd(const Vec& a, const Vec& b, const Vec& c) {  // one rounding, as vfmadd
    Vec r;
    for (int i = 0; i < 16; ++i) r.v[i] = std::fma(a.v[i], b.v[i], c.v[i]);
    return r;
  }
  static Vec add(const Vec& a, const Vec& b) {
    Vec r;
    for (int i = 0; i < 16; ++i) r.v[i] = a.v[i] + b.v[i];
    return r;
  }
};

using Kernel = sgemm::Avx512Kernel<EmulatedLanes>;

Matrix<float> randn(Index r, Index c, std::mt19937_64& rng) {
  Matrix<float> m(r, c);
  fillNormal(m, rng);
  return m;
}

// C block of a taller matrix (rows past m are a border that must stay as it was).
constexpr Index kBorder = 3;

void product(Matrix<float>& c_outer, Index m, const Matrix<float>& a, bool ta,
             const Matrix<float>& b, bool tb, bool accumulate) {
  const Index k = ta ? a.rows() : a.cols(), n = tb ? b.rows() : b.cols();
  sgemm::blockedProduct<Kernel>(m, n, k, a.data(), a.outerStride(), ta, b.data(), b.outerStride(),
                                tb, c_outer.data(), c_outer.outerStride(), accumulate);
}

// All four transpose combinations, accumulate and assign, against Eigen's product; the
// border rows of C untouched.
void checkAgainstEigen(Index m, Index n, Index k) {
  std::mt19937_64 rng(m * 1000003 + n * 1009 + k);
  for (int ta = 0; ta < 2; ++ta)
    for (int tb = 0; tb < 2; ++tb) {
      const Matrix<float> a = ta ? randn(k, m, rng) : randn(m, k, rng);
      const Matrix<float> b = tb ? randn(n, k, rng) : randn(k, n, rng);
      const Matrix<float> opa = ta ? Matrix<float>(a.transpose()) : a;
      const Matrix<float> opb = tb ? Matrix<float>(b.transpose()) : b;
      const Matrix<float> expected = opa * opb;
      Matrix<float> c = randn(m + kBorder, n, rng);
      const Matrix<float> c0 = c;
      const double scale = 1.0 + expected.cwiseAbs().maxCoeff();
      product(c, m, a, ta, b, tb, true);
      EXPECT_LT((c.topRows(m) - c0.topRows(m) - expected).cwiseAbs().maxCoeff() / scale, 1e-5)
          << m << "x" << n << "x" << k << " ta " << ta << " tb " << tb;
      product(c, m, a, ta, b, tb, false);
      EXPECT_LT((c.topRows(m) - expected).cwiseAbs().maxCoeff() / scale, 1e-5)
          << m << "x" << n << "x" << k << " ta " << ta << " tb " << tb;
      EXPECT_TRUE(c.bottomRows(kBorder) == c0.bottomRows(kBorder))
          << "wrote past C: " << m << "x" << n << "x" << k << " ta " << ta << " tb " << tb;
    }
}

}  // namespace

// Tiles of 32 x 12, blocks of 256 deep, 128 rows, 2040 columns: every edge below is off a
// multiple, and each side of every block limit; one row and one column included (an
// AVX-512 build sends every product here).
TEST(Avx512Kernel, EdgesMatchEigen) {
  for (Index m : {1, 2, 15, 16, 17, 31, 32, 33, 127, 128, 129, 200})
    for (Index n : {2, 11, 12, 13, 25})
      for (Index k : {1, 7, 255, 256, 257}) checkAgainstEigen(m, n, k);
  for (Index k : {1, 300}) checkAgainstEigen(47, 1, k);
  checkAgainstEigen(40, 2053, 30);  // past one B block of columns
}

// What the incremental belief tick relies on in an AVX-512 build, where every layer runs
// on this kernel: a column multiplied alone (the one-column path) has the bits it has in
// the product of its whole window, for layer widths and depths as our models have
// (6-row heads, 200- to 470-wide layers, deeper than one 256 block).
TEST(Avx512Kernel, OneColumnHasItsBitsInTheWindowsProduct) {
  std::mt19937_64 rng(5);
  for (Index m : {2, 6, 47, 200, 300})
    for (Index k : {21, 200, 300, 470})
      for (Index window : {2, 10, 32}) {
        const Matrix<float> a = randn(m, k, rng), b = randn(k, window, rng);
        Matrix<float> whole(m, window), column(m, 1);
        sgemm::blockedProduct<Kernel>(m, window, k, a.data(), m, false, b.data(), k, false,
                                      whole.data(), m, false);
        for (Index j = 0; j < window; ++j) {
          sgemm::blockedProduct<Kernel>(m, 1, k, a.data(), m, false, b.col(j).data(), k, false,
                                        column.data(), m, false);
          ASSERT_TRUE(column == whole.col(j))
              << "column " << j << " of " << m << "x" << window << "x" << k;
        }
      }
}

#if defined(__AVX512F__)
// On an AVX-512 machine: the intrinsics give the emulation's bits, so every check above
// holds for the products the build runs; and sgemmBlocked is this kernel.
TEST(Avx512Kernel, IntrinsicsGiveTheEmulationsBits) {
  ASSERT_STREQ(sgemmKernelName(), "avx512");
  using Hardware = sgemm::Avx512Kernel<sgemm::Avx512Lanes>;
  std::mt19937_64 rng(11);
  for (Index m : {1, 15, 17, 32, 33, 129, 300})
    for (Index n : {1, 2, 12, 13, 25})
      for (Index k : {1, 7, 256, 257, 470})
        for (int ta = 0; ta < 2; ++ta)
          for (int tb = 0; tb < 2; ++tb) {
            const Matrix<float> a = ta ? randn(k, m, rng) : randn(m, k, rng);
            const Matrix<float> b = tb ? randn(n, k, rng) : randn(k, n, rng);
            const Matrix<float> c0 = randn(m + kBorder, n, rng);
            for (bool accumulate : {true, false}) {
              Matrix<float> emulated = c0, hardware = c0, built = c0;
              product(emulated, m, a, ta, b, tb, accumulate);
              sgemm::blockedProduct<Hardware>(m, n, k, a.data(), a.outerStride(), ta, b.data(),
                                              b.outerStride(), tb, hardware.data(),
                                              hardware.outerStride(), accumulate);
              sgemmBlocked(m, n, k, a.data(), a.outerStride(), ta, b.data(), b.outerStride(), tb,
                           built.data(), built.outerStride(), accumulate);
              ASSERT_TRUE(hardware == emulated) << m << "x" << n << "x" << k << " ta " << ta
                                                << " tb " << tb << " acc " << accumulate;
              ASSERT_TRUE(built == emulated) << m << "x" << n << "x" << k;
            }
          }
}
#endif

#else

TEST(Avx512Kernel, EdgesMatchEigen) { GTEST_SKIP() << "the blocking needs AVX2 + FMA"; }

#endif
