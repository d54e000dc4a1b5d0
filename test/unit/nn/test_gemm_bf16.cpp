#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "cemrl/nn/gemm.h"
#include "cemrl/nn/gemm_bf16.h"
#include "cemrl/nn/linear.h"
#include "cemrl/nn/random.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define CEMRL_TEST_BF16_X86 1
#endif

using namespace cemrl::nn;

namespace {

std::uint32_t bitsOf(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

float fromBits(std::uint32_t u) {
  float x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

constexpr bool kTransposes[2] = {false, true};
constexpr Index kSizes[] = {1, 7, 33, 300};
// Depths: 1 and 7 odd (padded pair), 33 odd across a 32-float conversion chunk, 300 in
// two depth blocks, 515 odd in three.
constexpr Index kDepths[] = {1, 7, 33, 300, 515};

// Operands and result stored with leading dimensions larger than their rows, so that the
// kernels' strides are exercised and writes past a column show up in the guard rows.
struct Product {
  Index m, n, k;
  bool ta, tb;
  Index lda, ldb, ldc;
  std::vector<float> a, b, c;

  Product(Index m_, Index n_, Index k_, bool ta_, bool tb_)
      : m(m_), n(n_), k(k_), ta(ta_), tb(tb_) {
    lda = (ta ? k : m) + 3;
    ldb = (tb ? n : k) + 5;
    ldc = m + 2;
    a.assign(lda * (ta ? m : k), 0.0f);
    b.assign(ldb * (tb ? k : n), 0.0f);
    c.assign(ldc * n, 0.0f);
  }
  float& opA(Index i, Index p) { return ta ? a[p + i * lda] : a[i + p * lda]; }
  float& opB(Index p, Index j) { return tb ? b[j + p * ldb] : b[p + j * ldb]; }
  float& C(Index i, Index j) { return c[i + j * ldc]; }

  // Every stored element, guards included, then the guards of C set to a marker.
  void fill(std::mt19937_64& rng, double scale) {
    for (float& x : a) x = static_cast<float>(scale * standardNormal(rng));
    for (float& x : b) x = static_cast<float>(scale * standardNormal(rng));
    for (float& x : c) x = static_cast<float>(standardNormal(rng));
    for (Index j = 0; j < n; ++j)
      for (Index i = m; i < ldc; ++i) C(i, j) = kGuard;
  }
  void run(bool accumulate, Bf16Kernel kernel) {
    gemmBf16(m, n, k, a.data(), lda, ta, b.data(), ldb, tb, c.data(), ldc, accumulate, kernel);
  }
  bool guardsIntact() const {
    for (Index j = 0; j < n; ++j)
      for (Index i = m; i < ldc; ++i)
        if (bitsOf(c[i + j * ldc]) != bitsOf(kGuard)) return false;
    return true;
  }
  std::string name(bool accumulate) const {
    return std::to_string(m) + "x" + std::to_string(n) + "x" + std::to_string(k) +
           (ta ? " A^T" : " A") + (tb ? " B^T" : " B") + (accumulate ? " +=" : " =");
  }
  static constexpr float kGuard = 12345.0f;
};

// op(A) op(B) in double (exact to about 2^-53 k, far below the bounds tested) and
// |op(A)| |op(B)| (sum of |a||b| per element), with the operands as given or rounded to
// bf16 first.
void exactProduct(Product& p, bool rounded, Matrix<double>& sum, Matrix<double>& abs_sum) {
  Matrix<double> a(p.m, p.k), b(p.k, p.n);
  for (Index q = 0; q < p.k; ++q) {
    for (Index i = 0; i < p.m; ++i) a(i, q) = rounded ? roundToBf16(p.opA(i, q)) : p.opA(i, q);
    for (Index j = 0; j < p.n; ++j) b(q, j) = rounded ? roundToBf16(p.opB(q, j)) : p.opB(q, j);
  }
  sum = a * b;
  abs_sum = a.cwiseAbs() * b.cwiseAbs();
}

// Bound on |C - exact| / sum |a||b|: each operand is rounded with relative error at most
// 2^-8 (8 significant bits, round to nearest), so a product is off by at most
// 2^-7 + 2^-16 relative; fp32 summation of k products in blocks, plus the add to C,
// at most (k + 4) 2^-24 (first order, far from the k 2^-24 ~ 1 regime here).
double operandBound(Index k) { return 0x1p-7 + 0x1p-16 + (k + 4) * 0x1p-24; }
double summationBound(Index k) { return (k + 4) * 0x1p-24; }

// The kernels under test here: the hardware where the CPU has it, the emulation always.
std::vector<Bf16Kernel> kernelsHere() {
  std::vector<Bf16Kernel> kernels = {Bf16Kernel::Emulated};
  if (haveBf16Hardware()) kernels.push_back(Bf16Kernel::Hardware);
  return kernels;
}

const char* kernelName(Bf16Kernel kernel) {
  return kernel == Bf16Kernel::Hardware ? "hardware" : "emulated";
}

}  // namespace

// ------------------------------------------------------------------ conversion

TEST(Bf16Conversion, RoundsToNearestEvenOnEdgeValues) {
  struct Case {
    std::uint32_t in;
    std::uint16_t out;
  };
  const Case cases[] = {
      {0x3f800000u, 0x3f80},  // 1 exact
      {0x3f807fffu, 0x3f80},  // just under half an ulp: down
      {0x3f808000u, 0x3f80},  // tie, even below: stays
      {0x3f808001u, 0x3f81},  // just over half: up
      {0x3f818000u, 0x3f82},  // tie, odd below: up to even
      {0xbf818000u, 0xbf82},  // the same with a sign
      {0x3fff8000u, 0x4000},  // tie carries into the exponent
      {0x7f7f7fffu, 0x7f7f},  // under half below the largest: stays finite
      {0x7f7f8000u, 0x7f80},  // tie at the top rounds to even: inf
      {0x7f7fffffu, 0x7f80},  // FLT_MAX overflows to inf
      {0xff7fffffu, 0xff80},  // and -FLT_MAX to -inf
      {0x7f800000u, 0x7f80},  // inf
      {0xff800000u, 0xff80},  // -inf
      {0x00000000u, 0x0000},  // +0
      {0x80000000u, 0x8000},  // -0
      {0x00000001u, 0x0000},  // smallest denormal: zero
      {0x007fffffu, 0x0000},  // largest denormal: zero, though nearest would be FLT_MIN
      {0x807fffffu, 0x8000},  // negative denormal: -0
      {0x00800000u, 0x0080},  // FLT_MIN is kept
      {0x00808000u, 0x0080},  // tie at FLT_MIN: even
      {0x7fc00000u, 0x7fc0},  // quiet NaN
      {0x7f800001u, 0x7fc0},  // signalling NaN, payload only in the low bits: quiet, not inf
      {0x7f810000u, 0x7fc1},  // signalling NaN: quiet bit set, payload kept
      {0xffffffffu, 0xffff},  // all-ones NaN
      {0xff80ffffu, 0xffc0},  // negative signalling NaN that rounding would carry to -inf
  };
  for (const Case& c : cases) {
    EXPECT_EQ(bf16FromFloat(fromBits(c.in)), c.out) << std::hex << c.in;
  }
  EXPECT_TRUE(std::isnan(roundToBf16(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(roundToBf16(std::numeric_limits<float>::infinity()),
            std::numeric_limits<float>::infinity());
}

TEST(Bf16Conversion, EveryBf16RoundTripsExceptDenormalsAndSignallingNaNs) {
  for (std::uint32_t h = 0; h < 0x10000u; ++h) {
    const auto bits = static_cast<std::uint16_t>(h);
    const float x = floatFromBf16(bits);
    EXPECT_EQ(bitsOf(x), h << 16);
    std::uint16_t expected = bits;
    if ((h & 0x7f80u) == 0) expected = static_cast<std::uint16_t>(h & 0x8000u);  // denormal
    else if ((h & 0x7fffu) > 0x7f80u) expected = static_cast<std::uint16_t>(h | 0x40u);  // NaN
    ASSERT_EQ(bf16FromFloat(x), expected) << std::hex << h;
  }
}

TEST(Bf16Conversion, IsTheNearestBf16ForRandomFloats) {
  std::mt19937_64 rng(7);
  for (int t = 0; t < 200000; ++t) {
    const float x = fromBits(static_cast<std::uint32_t>(rng()));
    if (!std::isfinite(x) || std::abs(x) < std::numeric_limits<float>::min()) continue;
    const float r = roundToBf16(x);
    if (std::isinf(r)) {
      // Overflow only from halfway past the largest bf16 (0x7f7f) on, as IEEE rounding.
      ASSERT_GE(bitsOf(std::abs(x)), 0x7f7f8000u) << std::hex << bitsOf(x);
      continue;
    }
    // The two bf16 neighbours of x (truncation and one ulp away from zero).
    const float down = floatFromBf16(static_cast<std::uint16_t>(bitsOf(x) >> 16));
    const float up = floatFromBf16(static_cast<std::uint16_t>((bitsOf(x) >> 16) + 1));
    const double e = std::abs(double(r) - double(x));
    ASSERT_LE(e, std::min(std::abs(double(down) - x), std::abs(double(up) - x)))
        << std::hex << bitsOf(x);
  }
}

#if defined(CEMRL_TEST_BF16_X86)
namespace {
__attribute__((target("avx512bf16,avx512f,avx512bw,avx512vl"))) void hardwareConvert(
    const float* x, std::uint16_t* out) {
  const __m512i words =
      (__m512i)_mm512_cvtne2ps_pbh(_mm512_loadu_ps(x + 16), _mm512_loadu_ps(x));
  _mm512_storeu_si512(out, words);
}
}  // namespace
#endif

TEST(Bf16Conversion, MatchesTheInstruction) {
#if defined(CEMRL_TEST_BF16_X86)
  if (!haveBf16Hardware()) GTEST_SKIP() << "this CPU has no AVX512-BF16 (vcvtne2ps2bf16)";
  // Every upper half with low halves at and around the rounding boundary, and random.
  std::mt19937_64 rng(3);
  const std::uint32_t lows[] = {0x0000, 0x0001, 0x7fff, 0x8000, 0x8001, 0xffff, 0x4000, 0xc000};
  float x[32];
  std::uint16_t hw[32];
  for (std::uint32_t hi = 0; hi < 0x10000u; ++hi) {
    for (int i = 0; i < 32; ++i) {
      const std::uint32_t low = i < 16 ? lows[i % 8] : static_cast<std::uint32_t>(rng() & 0xffff);
      x[i] = fromBits(hi << 16 | low);
    }
    hardwareConvert(x, hw);
    for (int i = 0; i < 32; ++i) ASSERT_EQ(bf16FromFloat(x[i]), hw[i]) << std::hex << bitsOf(x[i]);
  }
#else
  GTEST_SKIP() << "not an x86-64 GCC build: no AVX512-BF16 to compare with";
#endif
}

// ------------------------------------------------------------------ products

TEST(GemmBf16, ErrorAgainstFp32IsWithinBf16OperandRounding) {
  std::mt19937_64 rng(11);
  for (Index m : kSizes)
    for (Index n : kSizes)
      for (Index k : kDepths)
        for (bool ta : kTransposes)
          for (bool tb : kTransposes)
            for (bool accumulate : {false, true}) {
              Product input(m, n, k, ta, tb);
              input.fill(rng, 1.0);
              Matrix<double> exact, abs_sum, exact_rounded, abs_rounded;
              exactProduct(input, false, exact, abs_sum);
              exactProduct(input, true, exact_rounded, abs_rounded);
              for (Bf16Kernel kernel : kernelsHere()) {
                Product p = input;
                p.run(accumulate, kernel);
                const std::string what = std::string(kernelName(kernel)) + " " + p.name(accumulate);
                ASSERT_TRUE(p.guardsIntact()) << what;
                double worst = 0.0, worst_rounded = 0.0;
                for (Index j = 0; j < n; ++j)
                  for (Index i = 0; i < m; ++i) {
                    const double before = accumulate ? input.C(i, j) : 0.0;
                    const double got = double(p.C(i, j)) - before;
                    // The add to C rounds once more, relative to C's own size.
                    const double slack = std::abs(before) * 0x1p-24;
                    worst = std::max(worst, (std::abs(got - exact(i, j)) - slack) / abs_sum(i, j));
                    worst_rounded =
                        std::max(worst_rounded,
                                 (std::abs(got - exact_rounded(i, j)) - slack) / abs_rounded(i, j));
                  }
                EXPECT_LE(worst, operandBound(k)) << what;
                // Against the product of the rounded operands only fp32 summation is left:
                // this fails if the kernel multiplies unrounded (or wrongly rounded) values.
                EXPECT_LE(worst_rounded, summationBound(k)) << what;
              }
            }
}

TEST(GemmBf16, RoundingIsVisibleAgainstFp32) {
  // Guards the tests above against a kernel that silently computes in fp32: on random
  // operands the bf16 error is of the order 2^-9 of sum |a||b|, far above fp32's.
  std::mt19937_64 rng(12);
  for (Bf16Kernel kernel : kernelsHere()) {
    Product p(64, 48, 100, false, false);
    p.fill(rng, 1.0);
    p.run(false, kernel);
    Matrix<double> exact, abs_sum;
    exactProduct(p, false, exact, abs_sum);
    double worst = 0.0;
    for (Index j = 0; j < p.n; ++j)
      for (Index i = 0; i < p.m; ++i)
        worst = std::max(worst, std::abs(p.C(i, j) - exact(i, j)) / abs_sum(i, j));
    EXPECT_GT(worst, 0x1p-12) << kernelName(kernel);
  }
}

TEST(GemmBf16, HardwareAndEmulationGiveTheSameBits) {
  if (!haveBf16Hardware()) GTEST_SKIP() << "this CPU has no AVX512-BF16: only the emulation runs";
  std::mt19937_64 rng(13);
  // Scale 1: ordinary values. 2^-64: products near 2^-128, denormal in fp32, so the
  // flush of denormal FMA results is exercised (half the sums end up 0 or tiny).
  for (double scale : {1.0, 0x1p-64})
    for (Index m : kSizes)
      for (Index n : kSizes)
        for (Index k : kDepths)
          for (bool ta : kTransposes)
            for (bool tb : kTransposes)
              for (bool accumulate : {false, true}) {
                Product hw(m, n, k, ta, tb);
                hw.fill(rng, scale);
                Product emu = hw;
                hw.run(accumulate, Bf16Kernel::Hardware);
                emu.run(accumulate, Bf16Kernel::Emulated);
                for (Index j = 0; j < n; ++j)
                  for (Index i = 0; i < m; ++i)
                    ASSERT_EQ(bitsOf(hw.C(i, j)), bitsOf(emu.C(i, j)))
                        << hw.name(accumulate) << " scale " << scale << " at " << i << "," << j
                        << ": " << hw.C(i, j) << " vs " << emu.C(i, j);
              }
}

TEST(GemmBf16, ManyColumnsSpanSeveralBlocks) {
  // More columns than the hardware kernel's B block (2040) and rows than its A block (128),
  // each transpose pair: bits as the emulation's, error as bounded above.
  std::mt19937_64 rng(18);
  for (bool ta : kTransposes)
    for (bool tb : kTransposes) {
      Product input(130, 2100, 41, ta, tb);
      input.fill(rng, 1.0);
      Matrix<double> exact, abs_sum;
      exactProduct(input, false, exact, abs_sum);
      std::vector<Product> results;
      for (Bf16Kernel kernel : kernelsHere()) {
        results.push_back(input);
        results.back().run(true, kernel);
        const Product& p = results.back();
        ASSERT_TRUE(p.guardsIntact()) << kernelName(kernel);
        double worst = 0.0;
        for (Index j = 0; j < p.n; ++j)
          for (Index i = 0; i < p.m; ++i) {
            const double before = input.c[i + j * p.ldc];
            const double got = double(p.c[i + j * p.ldc]) - before;
            worst = std::max(worst, (std::abs(got - exact(i, j)) - std::abs(before) * 0x1p-24) /
                                        abs_sum(i, j));
          }
        EXPECT_LE(worst, operandBound(41)) << kernelName(kernel) << " " << p.name(true);
      }
      if (results.size() == 2) {
        EXPECT_EQ(std::memcmp(results[0].c.data(), results[1].c.data(),
                              sizeof(float) * results[0].c.size()),
                  0)
            << ta << tb;
      }
    }
}

TEST(GemmBf16, HardwareAndEmulationAgreeOnSpecialValues) {
  if (!haveBf16Hardware()) GTEST_SKIP() << "this CPU has no AVX512-BF16: only the emulation runs";
  std::mt19937_64 rng(14);
  const float specials[] = {std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::denorm_min(),
                            -std::numeric_limits<float>::min(),
                            std::numeric_limits<float>::max(),
                            0.0f,
                            -0.0f,
                            fromBits(0x3f808000u)};
  for (bool ta : kTransposes)
    for (bool tb : kTransposes) {
      Product hw(40, 30, 77, ta, tb);
      hw.fill(rng, 1.0);
      // Sparse specials: most columns stay finite, some rows/columns carry inf or NaN.
      for (int t = 0; t < 40; ++t) {
        const float s = specials[rng() % (sizeof specials / sizeof specials[0])];
        if (rng() % 2) hw.opA(rng() % hw.m, rng() % hw.k) = s;
        else hw.opB(rng() % hw.k, rng() % hw.n) = s;
      }
      Product emu = hw;
      hw.run(false, Bf16Kernel::Hardware);
      emu.run(false, Bf16Kernel::Emulated);
      int nans = 0;
      for (Index j = 0; j < hw.n; ++j)
        for (Index i = 0; i < hw.m; ++i) {
          const float x = hw.C(i, j), y = emu.C(i, j);
          if (std::isnan(x) || std::isnan(y)) {
            // NaN payloads are unspecified (gemm_bf16.h); NaN-ness is not.
            EXPECT_TRUE(std::isnan(x) && std::isnan(y)) << i << "," << j << ": " << x << " " << y;
            ++nans;
          } else {
            ASSERT_EQ(bitsOf(x), bitsOf(y)) << i << "," << j << ": " << x << " vs " << y;
          }
        }
      EXPECT_GT(nans, 0);  // the specials did reach the sums
    }
}

TEST(GemmBf16, FlushesTinyResultsAsTheInstructionDoes) {
  // One element, depth 4, summed as the instruction does: depth 1, 0, 3, 2. Depths 1 and
  // 0 make 2^-126 + 2^-149; depth 3 adds a product p; depth 2 adds 0 x 0.
  //  p = -3 2^-150: exact 2^-126 - 2^-150, which rounds to FLT_MIN in the denormal
  //    format but is tiny before it (24 bits, unbounded exponent): Zen 5 gives +0;
  //  p = -5 2^-151: exact 2^-126 - 2^-151 rounds to 2^-126 either way: FLT_MIN;
  //  p = -2^-126 - 2^-149 + 2^-140 (made of two products): denormal, flushed to +0.
  struct Case {
    float a3, b3;
    float expected;
  };
  const Case cases[] = {
      {3 * 0x1p-75f, -0x1p-75f, 0.0f},
      {5 * 0x1p-76f, -0x1p-75f, std::numeric_limits<float>::min()},
  };
  for (Bf16Kernel kernel : kernelsHere())
    for (const Case& t : cases) {
      const float a[4] = {0x1p-75f, 0x1p-63f, 0.0f, t.a3};
      const float b[4] = {0x1p-74f, 0x1p-63f, 0.0f, t.b3};
      float c = 1.0f;
      gemmBf16(1, 1, 4, a, 1, false, b, 4, false, &c, 1, false, kernel);
      EXPECT_EQ(bitsOf(c), bitsOf(t.expected)) << kernelName(kernel) << " " << t.a3 << " gives " << c;
    }
  // Denormal sums flush to a zero of their sign: depth 1 gives +-2^-140, flushed to +-0;
  // depth 0 adds -0 x 0 = -0, which keeps -0 and turns +0 to +0 (to +0 had the flush
  // lost the sign).
  for (Bf16Kernel kernel : kernelsHere())
    for (float sign : {1.0f, -1.0f}) {
      const float a[2] = {-0.0f, sign * 0x1p-70f}, b[2] = {0.0f, 0x1p-70f};
      float c = 1.0f;
      gemmBf16(1, 1, 2, a, 1, false, b, 2, false, &c, 1, false, kernel);
      EXPECT_EQ(bitsOf(c), bitsOf(sign * 0.0f)) << kernelName(kernel) << " " << sign;
    }
}

TEST(GemmBf16, AColumnHasItsBitsWhateverTheOtherColumns) {
  std::mt19937_64 rng(15);
  for (Bf16Kernel kernel : kernelsHere())
    for (bool tb : kTransposes) {
      Product full(70, 29, 300, false, tb);
      full.fill(rng, 1.0);
      full.run(false, kernel);
      for (Index j : {Index(0), Index(13), Index(28)}) {
        // Column j alone (op(B)'s column j as a k x 1 matrix).
        Product one(70, 1, 300, false, false);
        for (Index p = 0; p < 300; ++p) {
          one.opB(p, 0) = full.opB(p, j);
          for (Index i = 0; i < 70; ++i) one.opA(i, p) = full.opA(i, p);
        }
        one.run(false, kernel);
        for (Index i = 0; i < 70; ++i)
          ASSERT_EQ(bitsOf(one.C(i, 0)), bitsOf(full.C(i, j))) << kernelName(kernel) << " " << j;
      }
    }
}

TEST(GemmBf16, EmptyDepthZeroesOrKeeps) {
  for (Bf16Kernel kernel : kernelsHere()) {
    std::vector<float> c(6, 3.0f);
    const float dummy = 1.0f;
    gemmBf16(2, 3, 0, &dummy, 2, false, &dummy, 1, false, c.data(), 2, true, kernel);
    for (float x : c) EXPECT_EQ(x, 3.0f);
    gemmBf16(2, 3, 0, &dummy, 2, false, &dummy, 1, false, c.data(), 2, false, kernel);
    for (float x : c) EXPECT_EQ(x, 0.0f);
  }
}

TEST(GemmBf16, HardwareKernelThrowsOnlyWithoutTheInstruction) {
  float a = 1.5f, b = 2.0f, c = 0.0f;
  if (haveBf16Hardware()) {
    gemmBf16(1, 1, 1, &a, 1, false, &b, 1, false, &c, 1, false, Bf16Kernel::Hardware);
    EXPECT_EQ(c, 3.0f);
    EXPECT_STREQ(bf16KernelName(), "avx512bf16");
  } else {
    EXPECT_THROW(
        gemmBf16(1, 1, 1, &a, 1, false, &b, 1, false, &c, 1, false, Bf16Kernel::Hardware),
        std::logic_error);
    EXPECT_STREQ(bf16KernelName(), "emulated");
  }
}

// ------------------------------------------------------------------ nn::gemm's flag

TEST(GemmPrecision, DefaultsToFp32AndScopesRestore) {
  EXPECT_EQ(gemmPrecision(), Precision::Fp32);
  {
    ScopedGemmPrecision bf16(Precision::Bf16);
    EXPECT_EQ(gemmPrecision(), Precision::Bf16);
    {
      ScopedGemmPrecision fp32(Precision::Fp32);
      EXPECT_EQ(gemmPrecision(), Precision::Fp32);
    }
    EXPECT_EQ(gemmPrecision(), Precision::Bf16);
    // Per thread: another thread starts at the default.
    Precision other = Precision::Bf16;
    std::thread([&] { other = gemmPrecision(); }).join();
    EXPECT_EQ(other, Precision::Fp32);
  }
  EXPECT_EQ(gemmPrecision(), Precision::Fp32);
}

TEST(GemmPrecision, NamesRoundTrip) {
  for (Precision p : {Precision::Fp32, Precision::Bf16})
    EXPECT_EQ(precisionFromName(precisionName(p)), p);
  EXPECT_FALSE(precisionFromName("fp16").has_value());
  EXPECT_FALSE(precisionFromName("BF16").has_value());
}

TEST(GemmPrecision, Bf16RoutesEveryFloatProductToTheBf16Kernel) {
  std::mt19937_64 rng(16);
  // Shapes that gemm sends to Eigen at fp32 (one row, one column, tiny) and to our kernel.
  const Index shapes[][3] = {{1, 9, 5}, {9, 1, 5}, {3, 4, 5}, {300, 256, 300}, {12, 256, 300}};
  for (const auto& s : shapes)
    for (bool ta : kTransposes)
      for (bool tb : kTransposes) {
        const Index m = s[0], n = s[1], k = s[2];
        Matrix<float> a(ta ? k : m, ta ? m : k), b(tb ? n : k, tb ? k : n);
        fillNormal(a, rng);
        fillNormal(b, rng);
        for (bool accumulate : {false, true}) {
          Matrix<float> c0(m, n);
          fillNormal(c0, rng);
          Matrix<float> fp32 = c0, bf16 = c0, direct = c0;
          gemm<float>(fp32, a, ta, b, tb, accumulate);
          {
            ScopedGemmPrecision scope(Precision::Bf16);
            gemm<float>(bf16, a, ta, b, tb, accumulate);
          }
          gemmBf16(m, n, k, a.data(), a.outerStride(), ta, b.data(), b.outerStride(), tb,
                   direct.data(), direct.outerStride(), accumulate);
          EXPECT_EQ(std::memcmp(bf16.data(), direct.data(), sizeof(float) * m * n), 0)
              << m << "x" << n << "x" << k << " " << ta << tb << accumulate;
          EXPECT_NE(std::memcmp(bf16.data(), fp32.data(), sizeof(float) * m * n), 0)
              << "the flag changed nothing at " << m << "x" << n << "x" << k;
        }
      }
  // gemm<double> ignores the flag: double products stay double (gradient checks).
  Matrix<double> a(5, 7), b(7, 3);
  fillNormal(a, rng);
  fillNormal(b, rng);
  Matrix<double> c(5, 3), expected = a * b;
  ScopedGemmPrecision scope(Precision::Bf16);
  gemm<double>(c, a, false, b, false, false);
  EXPECT_LT((c - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(GemmPrecision, ColumnsAsInUnderBf16GiveTheWholeProductsBits) {
  std::mt19937_64 rng(17);
  Matrix<float> a(200, 200), b(200, 32);
  fillNormal(a, rng);
  fillNormal(b, rng);
  ScopedGemmPrecision scope(Precision::Bf16);
  Matrix<float> full(200, 32);
  gemm<float>(full, a, false, b, false, false);
  Matrix<float> tail(200, 3);
  gemmColumnsAsIn<float>(tail, a, b.rightCols(3), 32);
  EXPECT_EQ(std::memcmp(tail.data(), full.rightCols(3).eval().data(), sizeof(float) * 200 * 3), 0);
}

TEST(GemmPrecision, ALayersForwardAndBackwardProductsTakeBf16) {
  // A SAC hidden layer (300 -> 300, batch 256): y = W x, dW = dY x^T, dX = W^T dY under
  // Bf16 each within the bf16 bound of its fp32 value (both carry fp32 summation error),
  // and none equal to it, so all three products went through the bf16 kernel.
  std::mt19937_64 rng(19);
  Linear<float> layer(300, 300);
  fillNormal(layer.weight(), rng);
  Matrix<float> x(300, 256), dy(300, 256);
  fillNormal(x, rng);
  fillNormal(dy, rng);
  auto run = [&](Precision precision, Matrix<float>& y, Matrix<float>& dw, Matrix<float>& dx) {
    ScopedGemmPrecision scope(precision);
    layer.zeroGrad();
    y = layer.forward(x);
    dx = layer.backward(dy);
    dw = layer.weightGrad();
  };
  Matrix<float> y32, dw32, dx32, y16, dw16, dx16;
  run(Precision::Fp32, y32, dw32, dx32);
  run(Precision::Bf16, y16, dw16, dx16);
  const Matrix<double> w = layer.weight().cast<double>().cwiseAbs();
  const Matrix<double> xa = x.cast<double>().cwiseAbs(), dya = dy.cast<double>().cwiseAbs();
  const Matrix<double> y_scale = w * xa, dw_scale = dya * xa.transpose(),
                       dx_scale = w.transpose() * dya;
  const double bound = operandBound(300) + summationBound(300);
  auto worst = [](const Matrix<float>& a, const Matrix<float>& b, const Matrix<double>& scale) {
    return ((a.cast<double>() - b.cast<double>()).cwiseAbs().array() / scale.array()).maxCoeff();
  };
  // The bias is zero (Linear starts so): y is the product alone.
  EXPECT_LE(worst(y16, y32, y_scale), bound);
  EXPECT_LE(worst(dw16, dw32, dw_scale), bound);
  EXPECT_LE(worst(dx16, dx32, dx_scale), bound);
  EXPECT_GT(worst(y16, y32, y_scale), 0.0);
  EXPECT_GT(worst(dw16, dw32, dw_scale), 0.0);
  EXPECT_GT(worst(dx16, dx32, dx_scale), 0.0);
}
