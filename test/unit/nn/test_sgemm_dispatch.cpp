// The run-time dispatch of our float kernel (sgemm_blocked.h): each variant that this CPU
// runs, forced through sgemmBlocked's kernel argument, against a scalar reference that
// sums as the kernels do (from zero, one fused multiply-add per depth in order, blocks
// of 256 depths added to C in order), so the check is exact, bit for bit; and Auto picks
// the widest variant the CPU has. The library is built for baseline x86-64 by default,
// the variants in their own files for AVX2 / AVX-512: this is where their code runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cemrl/nn/sgemm_blocked.h"

namespace cemrl::nn {
namespace {

constexpr Index kDepthBlock = 256;  // both variants' kKc
constexpr Index kBorder = 3;        // rows of C past m (ldc = m + 3): must stay untouched

// What the CPU (and OS) runs, asked here and not of the library, so that a wrong answer
// of the library's own check shows.
bool cpuHas(SgemmKernel kernel) {
#if defined(__GNUC__) && defined(__x86_64__)
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (kernel == SgemmKernel::Avx2) return avx2;
  if (kernel == SgemmKernel::Avx512) return avx2 && __builtin_cpu_supports("avx512f");
#endif
  (void)kernel;
  return false;
}

const char* nameOf(SgemmKernel kernel) {
  return kernel == SgemmKernel::Avx512 ? "avx512" : kernel == SgemmKernel::Avx2 ? "avx2" : "auto";
}

struct Operands {
  Index m, n, k;
  bool ta, tb;
  std::vector<float> a, b, c0;
  Index lda, ldb, ldc;
};

Operands make(Index m, Index n, Index k, bool ta, bool tb, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Operands o{m, n, k, ta, tb, {}, {}, {}, ta ? k : m, tb ? n : k, m + kBorder};
  o.a.resize(static_cast<std::size_t>(o.lda * (ta ? m : k)));
  o.b.resize(static_cast<std::size_t>(o.ldb * (tb ? k : n)));
  o.c0.resize(static_cast<std::size_t>(o.ldc * n));
  for (float& x : o.a) x = u(rng);
  for (float& x : o.b) x = u(rng);
  for (float& x : o.c0) x = u(rng);
  return o;
}

std::vector<float> reference(const Operands& o, bool accumulate) {
  std::vector<float> c = o.c0;
  for (Index j = 0; j < o.n; ++j)
    for (Index i = 0; i < o.m; ++i) {
      float& cij = c[static_cast<std::size_t>(i + j * o.ldc)];
      for (Index p0 = 0; p0 < o.k; p0 += kDepthBlock) {
        float s = 0.0f;
        for (Index p = p0; p < std::min(o.k, p0 + kDepthBlock); ++p) {
          const float aip = o.ta ? o.a[static_cast<std::size_t>(p + i * o.lda)]
                                 : o.a[static_cast<std::size_t>(i + p * o.lda)];
          const float bpj = o.tb ? o.b[static_cast<std::size_t>(j + p * o.ldb)]
                                 : o.b[static_cast<std::size_t>(p + j * o.ldb)];
          s = std::fma(aip, bpj, s);
        }
        cij = (p0 == 0 && !accumulate) ? s : cij + s;
      }
    }
  return c;
}

// quick: a few shapes only (Auto runs one of the variants checked in full).
void checkVariant(SgemmKernel kernel, bool quick = false) {
  std::mt19937 rng(17);
  struct Shape {
    Index m, n, k;
  };
  std::vector<Shape> shapes;
  // Tiles' row and column tails of both variants (16 x 6, 32 x 12), one column (the gemv
  // path), depths on each side of a block.
  for (Index m : {1, 5, 17, 33, 130})
    for (Index n : {1, 2, 7, 13, 25})
      for (Index k : {1, 3, 256, 257, 600})
        if (!quick || (m == 33 && k == 257)) shapes.push_back({m, n, k});
  // Past the AVX2 variant's in-place limit (1024 columns), its B block (2040 columns) and
  // both variants' A block (128 rows).
  shapes.push_back({130, 2100, 40});
  for (const Shape& s : shapes)
    for (int t = 0; t < 4; ++t) {
      const Operands o = make(s.m, s.n, s.k, t & 1, t & 2, rng);
      for (bool accumulate : {false, true}) {
        std::vector<float> c = o.c0;
        sgemmBlocked(o.m, o.n, o.k, o.a.data(), o.lda, o.ta, o.b.data(), o.ldb, o.tb,
                     c.data(), o.ldc, accumulate, kernel);
        const std::vector<float> expected = reference(o, accumulate);
        // Bitwise, the border rows included (they must still hold c0).
        ASSERT_EQ(std::memcmp(c.data(), expected.data(), c.size() * sizeof(float)), 0)
            << nameOf(kernel) << ": " << o.m << "x" << o.n << "x" << o.k << " ta " << o.ta
            << " tb " << o.tb << " accumulate " << accumulate;
      }
    }
}

void runOrSkip(SgemmKernel kernel) {
  if (!cpuHas(kernel)) {
    // A variant the CPU lacks must be refused, never run (it would die with SIGILL).
    EXPECT_FALSE(haveSgemmKernel(kernel));
    float x = 1.0f, y = 0.0f;
    EXPECT_THROW(sgemmBlocked(1, 1, 1, &x, 1, false, &x, 1, false, &y, 1, false, kernel),
                 std::logic_error);
    GTEST_SKIP() << "this CPU (or OS) lacks " << nameOf(kernel)
                 << (kernel == SgemmKernel::Avx512 ? " (AVX-512F)" : " (AVX2 + FMA)");
  }
  ASSERT_TRUE(haveSgemmKernel(kernel)) << "the CPU runs " << nameOf(kernel)
                                       << " but the build has no such variant";
  checkVariant(kernel);
}

TEST(SgemmDispatch, Avx2VariantIsExact) { runOrSkip(SgemmKernel::Avx2); }
TEST(SgemmDispatch, Avx512VariantIsExact) { runOrSkip(SgemmKernel::Avx512); }

// What every product of the build runs (gemm<float> through sgemmKernelPays).
TEST(SgemmDispatch, AutoIsTheWidestTheCpuRuns) {
  const char* name = sgemmKernelName();
  if (cpuHas(SgemmKernel::Avx512)) {
    ASSERT_NE(name, nullptr);
    EXPECT_STREQ(name, "avx512");
  } else if (cpuHas(SgemmKernel::Avx2)) {
    ASSERT_NE(name, nullptr);
    EXPECT_STREQ(name, "avx2");
  } else {
    EXPECT_EQ(name, nullptr);
    EXPECT_FALSE(sgemmKernelPays(300, 256, 300, false, false));
  }
  EXPECT_EQ(haveSgemmKernel(SgemmKernel::Auto), name != nullptr);
  if (name == nullptr) GTEST_SKIP() << "this CPU runs neither variant: Eigen's product only";
  checkVariant(SgemmKernel::Auto, true);
}

}  // namespace
}  // namespace cemrl::nn
