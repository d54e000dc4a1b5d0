#include "cemrl/nn/sgemm_avx512.h"

#include <algorithm>
#include <stdexcept>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace cemrl::nn {

#if defined(__AVX512F__)

namespace {

constexpr Index kMr = 32;    // rows of a micro-tile: two 16-float registers
constexpr Index kNr = 12;    // columns of a micro-tile: 2 x 12 = 24 accumulators
constexpr Index kKc = 256;   // depth of a block (B micro-panel 12 KiB, L1)
constexpr Index kMc = 128;   // rows of the packed A block (kMc x kKc floats: 128 KiB, L2)
constexpr Index kNc = 2040;  // columns of the packed B block (a multiple of kNr)

// Per-thread packing buffers, grown only when a larger block comes.
float* scratch(int which, Index size) {
  thread_local Vector<float> buffers[2];
  Vector<float>& v = buffers[which];
  if (v.size() < size) v.resize(size);
  return v.data();
}

// op(A)(i0 .. i0+mc, p0 .. p0+kc) into panels of kMr rows, each kc x kMr (row index
// fastest), rows past mc zero.
void packA(const float* a, Index lda, bool transpose, Index i0, Index mc, Index p0, Index kc,
           float* dst) {
  for (Index r0 = 0; r0 < mc; r0 += kMr) {
    const Index rows = std::min(kMr, mc - r0);
    float* panel = dst + r0 * kc;
    if (!transpose) {
      for (Index p = 0; p < kc; ++p) {
        const float* src = a + (i0 + r0) + (p0 + p) * lda;
        float* out = panel + p * kMr;
        std::copy(src, src + rows, out);
        std::fill(out + rows, out + kMr, 0.0f);
      }
    } else {
      if (rows < kMr) std::fill(panel, panel + kc * kMr, 0.0f);
      for (Index r = 0; r < rows; ++r) {
        const float* src = a + p0 + (i0 + r0 + r) * lda;
        for (Index p = 0; p < kc; ++p) panel[p * kMr + r] = src[p];
      }
    }
  }
}

// op(B)(p0 .. p0+kc, j0 .. j0+nc) into panels of kNr columns, each kc x kNr (column
// index fastest), columns past nc zero.
void packB(const float* b, Index ldb, bool transpose, Index p0, Index kc, Index j0, Index nc,
           float* dst) {
  for (Index c0 = 0; c0 < nc; c0 += kNr) {
    const Index cols = std::min(kNr, nc - c0);
    float* panel = dst + c0 * kc;
    if (!transpose) {
      if (cols < kNr) std::fill(panel, panel + kc * kNr, 0.0f);
      for (Index c = 0; c < cols; ++c) {
        const float* src = b + p0 + (j0 + c0 + c) * ldb;
        for (Index p = 0; p < kc; ++p) panel[p * kNr + c] = src[p];
      }
    } else {
      for (Index p = 0; p < kc; ++p) {
        const float* src = b + (j0 + c0) + (p0 + p) * ldb;
        float* out = panel + p * kNr;
        std::copy(src, src + cols, out);
        std::fill(out + cols, out + kNr, 0.0f);
      }
    }
  }
}

__mmask16 rowMask(Index rows) {
  return rows >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << rows) - 1u);
}

// C tile (rows x cols valid) += packed A panel (kc x kMr) * packed B panel (kc x kNr).
void microKernel(Index kc, const float* ap, const float* bp, float* c, Index ldc, Index rows,
                 Index cols) {
  __m512 lo[kNr], hi[kNr];
#pragma GCC unroll 12
  for (int j = 0; j < kNr; ++j) lo[j] = hi[j] = _mm512_setzero_ps();
  for (Index p = 0; p < kc; ++p) {
    const __m512 a0 = _mm512_loadu_ps(ap);
    const __m512 a1 = _mm512_loadu_ps(ap + 16);
#pragma GCC unroll 12
    for (int j = 0; j < kNr; ++j) {
      const __m512 bj = _mm512_set1_ps(bp[j]);
      lo[j] = _mm512_fmadd_ps(a0, bj, lo[j]);
      hi[j] = _mm512_fmadd_ps(a1, bj, hi[j]);
    }
    ap += kMr;
    bp += kNr;
  }
  const __mmask16 m0 = rowMask(rows), m1 = rowMask(std::max<Index>(rows - 16, 0));
  for (Index j = 0; j < cols; ++j) {
    float* cj = c + j * ldc;
    if (rows == kMr) {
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

}  // namespace

bool haveSgemmAvx512() { return true; }

void sgemmAvx512(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                 const float* b, Index ldb, bool transpose_b, float* c, Index ldc) {
  if (m <= 0 || n <= 0 || k <= 0) return;
  const Index kc_max = std::min(k, kKc);
  const Index mc_max = (std::min(m, kMc) + kMr - 1) / kMr * kMr;
  const Index nc_max = (std::min(n, kNc) + kNr - 1) / kNr * kNr;
  float* block_a = scratch(0, mc_max * kc_max);
  float* block_b = scratch(1, nc_max * kc_max);
  for (Index j0 = 0; j0 < n; j0 += kNc) {
    const Index nc = std::min(kNc, n - j0);
    for (Index p0 = 0; p0 < k; p0 += kKc) {
      const Index kc = std::min(kKc, k - p0);
      packB(b, ldb, transpose_b, p0, kc, j0, nc, block_b);
      for (Index i0 = 0; i0 < m; i0 += kMc) {
        const Index mc = std::min(kMc, m - i0);
        packA(a, lda, transpose_a, i0, mc, p0, kc, block_a);
        for (Index c0 = 0; c0 < nc; c0 += kNr) {
          const float* bp = block_b + c0 * kc;
          const Index cols = std::min(kNr, nc - c0);
          for (Index r0 = 0; r0 < mc; r0 += kMr) {
            microKernel(kc, block_a + r0 * kc, bp, c + (i0 + r0) + (j0 + c0) * ldc, ldc,
                        std::min(kMr, mc - r0), cols);
          }
        }
      }
    }
  }
}

#else

bool haveSgemmAvx512() { return false; }

void sgemmAvx512(Index, Index, Index, const float*, Index, bool, const float*, Index, bool,
                 float*, Index) {
  throw std::logic_error("sgemmAvx512: this build has no AVX-512");
}

#endif

}  // namespace cemrl::nn
