#include "cemrl/nn/gemm_bf16.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#if defined(__GNUC__) && defined(__x86_64__)
#define CEMRL_BF16_X86 1
#include <immintrin.h>

#include "cemrl/nn/sgemm_blocking.h"
// The hardware kernel's functions only: the rest of the build keeps its own -m flags and
// runs on CPUs without these instructions, which reach this code only after
// haveBf16Hardware() said yes.
#define CEMRL_BF16_TARGET __attribute__((target("avx512bf16,avx512f,avx512bw,avx512vl")))
#endif

namespace cemrl::nn {
namespace {

thread_local Precision t_precision = Precision::Fp32;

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

// Per-thread buffers, grown only for a larger product, so a training step at constant
// shapes does not touch the heap. Floats because the packed bf16 pairs are moved as
// 32-bit patterns (never as values: a float copy keeps the bits).
float* scratch(int which, Index size) {
  thread_local Vector<float> buffers[3];
  Vector<float>& v = buffers[which];
  if (v.size() < size) v.resize(size);
  return v.data();
}

void zeroColumns(Index m, Index n, float* c, Index ldc) {
  for (Index j = 0; j < n; ++j) std::fill(c + j * ldc, c + j * ldc + m, 0.0f);
}

// ------------------------------------------------------------------ emulation

// bf16FromFloat without branches, so that the packing loops vectorise.
inline std::uint32_t bf16Bits(float x) {
  const std::uint32_t u = bitsOf(x);
  const std::uint32_t rounded = (u + 0x7fffu + ((u >> 16) & 1u)) >> 16;
  const std::uint32_t nan = (u >> 16) | 0x0040u;
  const std::uint32_t r = (u & 0x7fffffffu) > 0x7f800000u ? nan : rounded;
  return (u & 0x7f800000u) == 0 ? (u >> 16) & 0x8000u : r;
}

inline float bf16Value(float x) { return fromBits(bf16Bits(x) << 16); }

constexpr std::uint32_t kMinNormalBits = 0x00800000u;  // FLT_MIN

// One FMA of vdpbf16ps (gemm_bf16.h), exactly: rounded to nearest even, then flushed to a
// zero of its sign when tiny as x86 detects tininess, after rounding to 24 bits with an
// unbounded exponent, i.e. |exact| < 2^-126 (1 - 2^-25). fmaf's own rounding differs
// from that only where it returns +-FLT_MIN (an exact sum in [2^-126 - 2^-150,
// 2^-126 - 2^-151) rounds up to FLT_MIN in the denormal format, yet is tiny: Zen 5
// flushes it); there the sum in double decides: a bf16 product is exact in double, and
// one rounding to 53 bits cannot move a sum across that bound (the bound and every fp32
// are at least 2^-151 apart, far above double's 2^-179 steps near 2^-126, unless the
// product is too small to reach the bound at all).
inline float exactStep(float a, float b, float acc) {
  const float r = std::fma(a, b, acc);
  const std::uint32_t u = bitsOf(r), mag = u & 0x7fffffffu;
  if (mag < kMinNormalBits) return fromBits(u & 0x80000000u);
  if (mag == kMinNormalBits &&
      std::abs(std::fma(double(a), double(b), double(acc))) < 0x1p-126 - 0x1p-151)
    return fromBits(u & 0x80000000u);
  return r;
}

// The tile of the emulation: rows x columns of C summed together. Several columns give
// independent FMA chains (one chain is latency-bound, at a tenth of the FMA rate), and
// constant trip counts are the form that GCC's default -O2 vectoriser takes. 8 vector
// accumulators: 32 rows in 16-float registers, 16 in 8-float ones (an AVX2 build at -O2
// on Zen 5 ran the SAC products at 14 GFLOP/s with 32 rows, 19 with 16).
#if defined(__AVX512F__)
constexpr Index kRows = 32;
#else
constexpr Index kRows = 16;
#endif
constexpr Index kCols = 4;

// acc (kCols x kRows, from +0) = the pair-by-pair sums of a tile, kce depths of the
// packed blocks (ab: depth-major, mp rows; cols: kCols columns of kce).
#if defined(__x86_64__) && defined(__FMA__)
// x86 with FMA in the build: the FMAs themselves flush, with MXCSR's flush-to-zero, which
// detects tininess as vdpbf16ps does (after rounding; Zen 5 checked on the FLT_MIN edge
// in test_gemm_bf16), rounding to nearest even set for the tile whatever the caller's
// mode. 2.8x the software flush below (AVX-512 build at -O2, Zen 5). A call apart, its stores fenced before MXCSR is
// restored, so that the compiler cannot move the tile's FMAs out of the FTZ region nor
// the caller's C update into it.
__attribute__((noinline)) void sumTile(Index kce, const float* ab, Index mp, Index r0,
                                       const float* cols, float (*out)[kRows]) {
  const unsigned saved = _mm_getcsr();
  _mm_setcsr((saved & ~0x6000u) | 0x8000u);  // RC = nearest, FTZ on
  float acc[kCols][kRows] = {};
  for (Index q = 0; q < kce; q += 2) {
    const float* a_odd = ab + (q + 1) * mp + r0;
    const float* a_even = ab + q * mp + r0;
#pragma GCC unroll 4
    for (Index cc = 0; cc < kCols; ++cc) {
      const float b_odd = cols[cc * kce + q + 1], b_even = cols[cc * kce + q];
      for (Index l = 0; l < kRows; ++l)
        acc[cc][l] = std::fma(a_even[l], b_even, std::fma(a_odd[l], b_odd, acc[cc][l]));
    }
  }
  std::memcpy(out, acc, sizeof acc);
  asm volatile("" : : : "memory");
  _mm_setcsr(saved);
}
#else
// Elsewhere the flush in software: the fast loop flushes denormal results as exactStep
// does and marks any +-FLT_MIN result; a tile that had one (practically never: values
// within one fp32 step of FLT_MIN) is summed again with exactStep.
void sumTile(Index kce, const float* ab, Index mp, Index r0, const float* cols,
             float (*out)[kRows]) {
  float acc[kCols][kRows] = {};
  std::uint32_t marked[kCols][kRows] = {};
  for (Index q = 0; q < kce; q += 2) {
    const float* a_odd = ab + (q + 1) * mp + r0;
    const float* a_even = ab + q * mp + r0;
#pragma GCC unroll 4
    for (Index cc = 0; cc < kCols; ++cc) {
      const float b_odd = cols[cc * kce + q + 1], b_even = cols[cc * kce + q];
      for (Index l = 0; l < kRows; ++l) {
        std::uint32_t u = bitsOf(std::fma(a_odd[l], b_odd, acc[cc][l]));
        std::uint32_t mag = u & 0x7fffffffu;
        marked[cc][l] |= mag == kMinNormalBits;
        u = mag < kMinNormalBits ? u & 0x80000000u : u;
        u = bitsOf(std::fma(a_even[l], b_even, fromBits(u)));
        mag = u & 0x7fffffffu;
        marked[cc][l] |= mag == kMinNormalBits;
        acc[cc][l] = fromBits(mag < kMinNormalBits ? u & 0x80000000u : u);
      }
    }
  }
  std::uint32_t any = 0;
  for (Index cc = 0; cc < kCols; ++cc)
    for (Index l = 0; l < kRows; ++l) any |= marked[cc][l];
  if (any) {
    for (Index cc = 0; cc < kCols; ++cc)
      for (Index l = 0; l < kRows; ++l) {
        float x = 0.0f;
        for (Index q = 0; q < kce; q += 2) {
          x = exactStep(ab[(q + 1) * mp + r0 + l], cols[cc * kce + q + 1], x);
          x = exactStep(ab[q * mp + r0 + l], cols[cc * kce + q], x);
        }
        acc[cc][l] = x;
      }
  }
  std::memcpy(out, acc, sizeof acc);
}
#endif

// The hardware's arithmetic on plain floats: per depth block, op(A) and op(B) rounded to
// bf16 (depth padded with +0 to even, rows to kRows, columns to kCols), each element
// summed pair by pair from +0 (sumTile), the odd depth of a pair first, then added to C
// (under the caller's MXCSR, as the hardware kernel's add).
void emulatedProduct(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                     const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                     bool accumulate) {
  const Index mp = (m + kRows - 1) / kRows * kRows;
  const Index np = (n + kCols - 1) / kCols * kCols;
  const Index kce_max = (std::min(k, kBf16DepthBlock) + 1) / 2 * 2;
  float* ab = scratch(0, mp * kce_max);  // op(A) block, depth-major: ab[p * mp + i]
  float* bb = scratch(1, np * kce_max);  // op(B) block, column-major: bb[j * kce + p]
  for (Index p0 = 0; p0 < k; p0 += kBf16DepthBlock) {
    const Index kc = std::min(kBf16DepthBlock, k - p0);
    const Index kce = (kc + 1) / 2 * 2;
    for (Index p = 0; p < kce; ++p) {
      float* row = ab + p * mp;
      std::fill(row, row + mp, 0.0f);
      if (p == kc) continue;
      if (transpose_a) {
        for (Index i = 0; i < m; ++i) row[i] = bf16Value(a[(p0 + p) + i * lda]);
      } else {
        const float* src = a + (p0 + p) * lda;
        for (Index i = 0; i < m; ++i) row[i] = bf16Value(src[i]);
      }
    }
    std::fill(bb, bb + np * kce, 0.0f);
    for (Index j = 0; j < n; ++j) {
      float* col = bb + j * kce;
      if (transpose_b) {
        for (Index p = 0; p < kc; ++p) col[p] = bf16Value(b[j + (p0 + p) * ldb]);
      } else {
        const float* src = b + p0 + j * ldb;
        for (Index p = 0; p < kc; ++p) col[p] = bf16Value(src[p]);
      }
    }
    const bool overwrite = !accumulate && p0 == 0;
    for (Index j0 = 0; j0 < n; j0 += kCols) {
      const float* cols = bb + j0 * kce;
      for (Index r0 = 0; r0 < m; r0 += kRows) {
        float acc[kCols][kRows];
        sumTile(kce, ab, mp, r0, cols, acc);
        const Index rows = std::min(kRows, m - r0);
        for (Index cc = 0; cc < std::min(kCols, n - j0); ++cc) {
          float* cj = c + (j0 + cc) * ldc + r0;
          for (Index l = 0; l < rows; ++l) cj[l] = overwrite ? acc[cc][l] : cj[l] + acc[cc][l];
        }
      }
    }
  }
}

// ------------------------------------------------------------------ hardware kernel

#if defined(CEMRL_BF16_X86)

// 32 x 12 register tile as our fp32 AVX-512 kernel: two 16-lane accumulators per column,
// 24 of the 32 registers, each vdpbf16ps doing 16 lanes x 2 depths. A panels hold, per
// depth pair, 32 rows of (bf16 at 2q, bf16 at 2q+1) dwords; B panels 12 such dwords,
// which the micro-kernel broadcasts straight from memory.
constexpr Index kMr = 32;
constexpr Index kNr = 12;
constexpr Index kKc = kBf16DepthBlock;  // B micro-panel 12 x 128 dwords = 6 KiB (L1)
constexpr Index kMc = 128;              // A block 128 x 128 dwords = 64 KiB (L2)
constexpr Index kNc = 2040;             // B block, a multiple of kNr

CEMRL_BF16_TARGET inline __mmask16 laneMask(Index n) {
  return n >= 16 ? __mmask16(0xFFFF) : n <= 0 ? __mmask16(0) : __mmask16((1u << n) - 1u);
}

// Word 2i from word i of `words` (the even depth), word 2i+1 from word 16+i (the odd).
alignas(64) constexpr std::uint16_t kInterleave[32] = {
    0, 16, 1, 17, 2,  18, 3,  19, 4,  20, 5,  21, 6,  22, 7,  23,
    8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31};

// Panels of W lanes (rows of op(A), columns of op(B)) whose lanes are contiguous: lane i,
// depth p at base[i + p * ld]. Two depths convert in one instruction, then interleave
// into pairs. Lanes past `count` and an odd depth's pad are +0.
template <Index W>
CEMRL_BF16_TARGET void packLanes(const float* base, Index ld, Index count, Index kc,
                                 float* dst) {
  constexpr Index kVectors = (W + 15) / 16;
  const Index kc2 = (kc + 1) / 2;
  const __m512i interleave = _mm512_load_si512(kInterleave);
  for (Index l0 = 0; l0 < count; l0 += W) {
    const Index lanes = std::min(W, count - l0);
    float* panel = dst + l0 * kc2;
    __mmask16 in[kVectors], out[kVectors];
    for (Index v = 0; v < kVectors; ++v) {
      in[v] = laneMask(lanes - 16 * v);
      out[v] = laneMask(W - 16 * v);
    }
    for (Index q = 0; q < kc2; ++q) {
      const float* even = base + l0 + 2 * q * ld;
      const bool has_odd = 2 * q + 1 < kc;
      for (Index v = 0; v < kVectors; ++v) {
        const __m512 e = _mm512_maskz_loadu_ps(in[v], even + 16 * v);
        const __m512 o = has_odd ? _mm512_maskz_loadu_ps(in[v], even + ld + 16 * v)
                                 : _mm512_setzero_ps();
        const __m512i words = (__m512i)_mm512_cvtne2ps_pbh(o, e);
        _mm512_mask_storeu_epi32(panel + q * W + 16 * v, out[v],
                                 _mm512_permutexvar_epi16(interleave, words));
      }
    }
  }
}

// One lane's kc contiguous depths as kc2 pairs: conversion in order is already the pair
// layout (an odd depth's pad +0).
CEMRL_BF16_TARGET inline void convertRun(const float* src, Index kc, float* out) {
  const Index kc2 = (kc + 1) / 2;
  for (Index p = 0; p < kc; p += 32) {
    const Index left = kc - p;
    const __m512 lo = _mm512_maskz_loadu_ps(laneMask(left), src + p);
    const __m512 hi = _mm512_maskz_loadu_ps(laneMask(left - 16), src + p + 16);
    const __m512i words = (__m512i)_mm512_cvtne2ps_pbh(hi, lo);
    _mm512_mask_storeu_epi32(out + p / 2, laneMask(kc2 - p / 2), words);
  }
}

// Panels of W lanes whose depths are contiguous: lane i, depth p at base[p + i * ld]
// (A^T of an input gradient). Each lane converts into `tmp` (W x kc2 dwords), then the
// 32-bit transpose of the fp32 kernel (SSE 4 x 4) puts them lane-fastest.
template <Index W>
CEMRL_BF16_TARGET void packDepth(const float* base, Index ld, Index count, Index kc,
                                 float* dst, float* tmp) {
  const Index kc2 = (kc + 1) / 2;
  for (Index l0 = 0; l0 < count; l0 += W) {
    const Index lanes = std::min(W, count - l0);
    for (Index i = 0; i < lanes; ++i) convertRun(base + (l0 + i) * ld, kc, tmp + i * kc2);
    sgemm::packStrided<W>(tmp, kc2, lanes, kc2, dst + l0 * kc2);
  }
}

// Dwords from one column of a column-major B panel to the next: a constant, so that the
// micro-kernel addresses all 12 columns from one pointer.
constexpr Index kBColStride = kKc / 2;

// op(B) with contiguous depths (B of every forward product: column j, depth p at
// base[p + j * ld]) packed column-major, kNr columns of kBColStride dwords a panel: the
// conversion writes the pairs in place and no transpose is needed (the transpose was
// most of the packing, which was most of a 6-row head's product on 2560 columns).
CEMRL_BF16_TARGET void packBColumns(const float* base, Index ld, Index count, Index kc,
                                    float* dst) {
  const Index kc2 = (kc + 1) / 2;
  const Index padded = (count + kNr - 1) / kNr * kNr;
  for (Index j = 0; j < padded; ++j) {
    float* out = dst + j * kBColStride;
    if (j < count) convertRun(base + j * ld, kc, out);
    else std::fill(out, out + kc2, 0.0f);
  }
}

// C tile (rows x cols valid) += A panel (kc2 pairs x kMr) * B panel (kc2 pairs x kNr), or
// = with overwrite (C then not read). kBoth false: rows <= 16, the upper half of the
// panel (zero padding) is skipped: m = 300 and 200 end in such a tile (5 % of the work).
// kBColumns: the B panel is column-major (packBColumns), else pair-major (packLanes).
template <bool kBoth, bool kBColumns>
CEMRL_BF16_TARGET void micro(Index kc2, const float* ap, const float* bp, float* c, Index ldc,
                             Index rows, Index cols, bool overwrite) {
  __m512 lo[kNr], hi[kNr];
#pragma GCC unroll 12
  for (int j = 0; j < kNr; ++j) lo[j] = hi[j] = _mm512_setzero_ps();
  for (Index q = 0; q < kc2; ++q) {
    const __m512bh a0 = (__m512bh)_mm512_loadu_si512(ap);
    const __m512bh a1 = kBoth ? (__m512bh)_mm512_loadu_si512(ap + 16) : a0;
#pragma GCC unroll 12
    for (int j = 0; j < kNr; ++j) {
      const float pair = kBColumns ? bp[j * kBColStride] : bp[j];
      const __m512bh bj = (__m512bh)_mm512_castps_si512(_mm512_set1_ps(pair));
      lo[j] = _mm512_dpbf16_ps(lo[j], a0, bj);
      if (kBoth) hi[j] = _mm512_dpbf16_ps(hi[j], a1, bj);
    }
    ap += kMr;
    bp += kBColumns ? 1 : kNr;
  }
  const __mmask16 m0 = laneMask(rows), m1 = kBoth ? laneMask(rows - 16) : __mmask16(0);
  // Constant indices (unrolled): a runtime index into lo/hi would keep them in memory.
#pragma GCC unroll 12
  for (int j = 0; j < kNr; ++j) {
    if (j >= cols) break;
    float* cj = c + j * ldc;
    if (overwrite) {
      _mm512_mask_storeu_ps(cj, m0, lo[j]);
      if (m1) _mm512_mask_storeu_ps(cj + 16, m1, hi[j]);
    } else if (rows == kMr) {
      _mm512_storeu_ps(cj, _mm512_add_ps(_mm512_loadu_ps(cj), lo[j]));
      _mm512_storeu_ps(cj + 16, _mm512_add_ps(_mm512_loadu_ps(cj + 16), hi[j]));
    } else {
      _mm512_mask_storeu_ps(cj, m0, _mm512_add_ps(_mm512_maskz_loadu_ps(m0, cj), lo[j]));
      if (m1) {
        _mm512_mask_storeu_ps(cj + 16, m1,
                              _mm512_add_ps(_mm512_maskz_loadu_ps(m1, cj + 16), hi[j]));
      }
    }
  }
}

// Blocked as our fp32 kernel (BLIS order): B block (kNc x kKc) packed once per depth
// block, A blocks (kMc x kKc) under it, a B micro-panel held in L1 across the A panels.
CEMRL_BF16_TARGET void hardwareProduct(Index m, Index n, Index k, const float* a, Index lda,
                                       bool transpose_a, const float* b, Index ldb,
                                       bool transpose_b, float* c, Index ldc,
                                       bool accumulate) {
  const Index kc2_max = (std::min(k, kKc) + 1) / 2;
  const Index mc_max = (std::min(m, kMc) + kMr - 1) / kMr * kMr;
  const Index nc_max = (std::min(n, kNc) + kNr - 1) / kNr * kNr;
  float* block_a = scratch(0, mc_max * kc2_max);
  // Column-major B panels (forward products) take kBColStride dwords a column.
  float* block_b = scratch(1, nc_max * (transpose_b ? kc2_max : kBColStride));
  float* tmp = scratch(2, kMr * kc2_max);
  for (Index j0 = 0; j0 < n; j0 += kNc) {
    const Index nc = std::min(kNc, n - j0);
    for (Index p0 = 0; p0 < k; p0 += kKc) {
      const Index kc = std::min(kKc, k - p0);
      const Index kc2 = (kc + 1) / 2;
      if (transpose_b) packLanes<kNr>(b + j0 + p0 * ldb, ldb, nc, kc, block_b);
      else packBColumns(b + p0 + j0 * ldb, ldb, nc, kc, block_b);
      for (Index i0 = 0; i0 < m; i0 += kMc) {
        const Index mc = std::min(kMc, m - i0);
        if (transpose_a) packDepth<kMr>(a + p0 + i0 * lda, lda, mc, kc, block_a, tmp);
        else packLanes<kMr>(a + i0 + p0 * lda, lda, mc, kc, block_a);
        for (Index c0 = 0; c0 < nc; c0 += kNr) {
          const float* bp = block_b + c0 * (transpose_b ? kc2 : kBColStride);
          const Index cols = std::min(kNr, nc - c0);
          for (Index r0 = 0; r0 < mc; r0 += kMr) {
            const Index rows = std::min(kMr, mc - r0);
            float* tile = c + (i0 + r0) + (j0 + c0) * ldc;
            const bool overwrite = !accumulate && p0 == 0;
            const float* ap = block_a + r0 * kc2;
            if (transpose_b) {
              if (rows > 16) micro<true, false>(kc2, ap, bp, tile, ldc, rows, cols, overwrite);
              else micro<false, false>(kc2, ap, bp, tile, ldc, rows, cols, overwrite);
            } else {
              if (rows > 16) micro<true, true>(kc2, ap, bp, tile, ldc, rows, cols, overwrite);
              else micro<false, true>(kc2, ap, bp, tile, ldc, rows, cols, overwrite);
            }
          }
        }
      }
    }
  }
}

bool detectBf16Hardware() {
  __builtin_cpu_init();
  // libgcc reports AVX-512 features only where the OS saves the ZMM and mask registers.
  return __builtin_cpu_supports("avx512bf16") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512f");
}

#else

bool detectBf16Hardware() { return false; }

#endif  // CEMRL_BF16_X86

}  // namespace

Precision gemmPrecision() { return t_precision; }
void setGemmPrecision(Precision precision) { t_precision = precision; }

const char* precisionName(Precision precision) {
  return precision == Precision::Bf16 ? "bf16" : "fp32";
}

std::optional<Precision> precisionFromName(std::string_view name) {
  if (name == "fp32") return Precision::Fp32;
  if (name == "bf16") return Precision::Bf16;
  return std::nullopt;
}

std::uint16_t bf16FromFloat(float x) {
  // Round to nearest even on the bits; a carry out of the mantissa raises the exponent
  // (up to inf at the top), as the hardware's integer add does.
  return static_cast<std::uint16_t>(bf16Bits(x));
}

float floatFromBf16(std::uint16_t bits) { return fromBits(std::uint32_t(bits) << 16); }

bool haveBf16Hardware() {
  static const bool have = detectBf16Hardware();
  return have;
}

const char* bf16KernelName() { return haveBf16Hardware() ? "avx512bf16" : "emulated"; }

void gemmBf16(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
              const float* b, Index ldb, bool transpose_b, float* c, Index ldc, bool accumulate,
              Bf16Kernel kernel) {
  if (kernel == Bf16Kernel::Hardware && !haveBf16Hardware())
    throw std::logic_error("gemmBf16: this CPU has no AVX512-BF16");
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {
    if (!accumulate) zeroColumns(m, n, c, ldc);
    return;
  }
#if defined(CEMRL_BF16_X86)
  if (kernel != Bf16Kernel::Emulated && haveBf16Hardware()) {
    hardwareProduct(m, n, k, a, lda, transpose_a, b, ldb, transpose_b, c, ldc, accumulate);
    return;
  }
#endif
  emulatedProduct(m, n, k, a, lda, transpose_a, b, ldb, transpose_b, c, ldc, accumulate);
}

}  // namespace cemrl::nn
