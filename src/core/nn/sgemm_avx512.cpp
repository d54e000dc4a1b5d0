#include "cemrl/nn/sgemm_avx512.h"

#include "cemrl/nn/packing_scratch.h"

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

__mmask16 rowMask(Index rows) {
  return rows >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << rows) - 1u);
}

// Packs `count` lanes (rows of op(A) or columns of op(B)) x kc depth into panels of W
// lanes, each kc x W with the lane index fastest, lanes past `count` zero. Element (lane
// i, depth p) is at base[i + p * ld] when lanes_contiguous, else at base[p + i * ld].
template <Index W>
void packPanels(const float* base, Index ld, bool lanes_contiguous, Index count, Index kc,
                float* dst) {
  constexpr Index kVectors = (W + 15) / 16;
  for (Index l0 = 0; l0 < count; l0 += W) {
    const Index lanes = std::min(W, count - l0);
    float* panel = dst + l0 * kc;
    if (lanes_contiguous) {
      // Masked vector copies: no call per panel row, the padding zeroed by the mask.
      __mmask16 in[kVectors], out[kVectors];
      for (Index v = 0; v < kVectors; ++v) {
        in[v] = rowMask(std::max<Index>(lanes - 16 * v, 0));
        out[v] = rowMask(W - 16 * v);
      }
      for (Index p = 0; p < kc; ++p) {
        const float* src = base + l0 + p * ld;
        for (Index v = 0; v < kVectors; ++v) {
          _mm512_mask_storeu_ps(panel + p * W + 16 * v, out[v],
                                _mm512_maskz_loadu_ps(in[v], src + 16 * v));
        }
      }
    } else {
      if (lanes < W) std::fill(panel, panel + kc * W, 0.0f);
      for (Index i = 0; i < lanes; ++i) {
        const float* src = base + (l0 + i) * ld;
        for (Index p = 0; p < kc; ++p) panel[p * W + i] = src[p];
      }
    }
  }
}

// op(A)(i0 .. i0+mc, p0 .. p0+kc) into panels of kMr rows.
void packA(const float* a, Index lda, bool transpose, Index i0, Index mc, Index p0, Index kc,
           float* dst) {
  packPanels<kMr>(transpose ? a + p0 + i0 * lda : a + i0 + p0 * lda, lda, !transpose, mc, kc,
                  dst);
}

// op(B)(p0 .. p0+kc, j0 .. j0+nc) into panels of kNr columns.
void packB(const float* b, Index ldb, bool transpose, Index p0, Index kc, Index j0, Index nc,
           float* dst) {
  packPanels<kNr>(transpose ? b + j0 + p0 * ldb : b + p0 + j0 * ldb, ldb, transpose, nc, kc,
                  dst);
}

// C tile (rows x cols valid) += packed A panel (kc x kMr) * packed B panel (kc x kNr),
// or = with overwrite (C is then not read).
void microKernel(Index kc, const float* ap, const float* bp, float* c, Index ldc, Index rows,
                 Index cols, bool overwrite) {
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

}  // namespace

bool haveSgemmAvx512() { return true; }

void sgemmAvx512(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                 const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                 bool accumulate) {
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {
    if (!accumulate)
      for (Index j = 0; j < n; ++j) std::fill(c + j * ldc, c + j * ldc + m, 0.0f);
    return;
  }
  const Index kc_max = std::min(k, kKc);
  const Index mc_max = (std::min(m, kMc) + kMr - 1) / kMr * kMr;
  const Index nc_max = (std::min(n, kNc) + kNr - 1) / kNr * kNr;
  float* block_a = packingScratch<float>(0, mc_max * kc_max);
  float* block_b = packingScratch<float>(1, nc_max * kc_max);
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
                        std::min(kMr, mc - r0), cols, !accumulate && p0 == 0);
          }
        }
      }
    }
  }
}

#else

bool haveSgemmAvx512() { return false; }

void sgemmAvx512(Index, Index, Index, const float*, Index, bool, const float*, Index, bool,
                 float*, Index, bool) {
  throw std::logic_error("sgemmAvx512: this build has no AVX-512");
}

#endif

}  // namespace cemrl::nn
