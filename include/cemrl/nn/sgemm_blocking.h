#pragma once

// The BLIS-style blocking that our float kernels share (sgemm_blocked.h is the API): the
// loop over blocks, the strided packing, and the one-column path. A template over the
// kernel so that a test can run the AVX-512 kernel's logic through it on an AVX2 CPU
// (sgemm_avx512_kernel.h). The loop and the one-column path need AVX2 + FMA in the
// translation unit (AVX-512 CPUs have both): the kernels' own files (sgemm_avx2.cpp,
// sgemm_avx512.cpp) are compiled with those flags, the rest of the build is not.
//
// Everything here is in an unnamed namespace: each file that includes this gets its own
// copy, compiled with that file's instruction set. As ordinary inline templates, one copy
// (say the AVX-512 file's packStrided) would be kept by the linker for the whole program,
// and a baseline caller (gemm_bf16.cpp's emulation) would run AVX-512 code on a CPU
// without it.

#include <algorithm>

#include "cemrl/nn/types.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace cemrl::nn::sgemm {

// Packing buffer `which` (0 or 1) of the calling thread, at least `size` floats
// (nn::packingScratch): not inline, so that the Eigen code behind it is compiled once, at
// the baseline, and not in the kernels' files.
float* blockScratch(int which, Index size);

namespace {

// One panel (W lanes x kc depth, lane index fastest) from lanes that are strided (lane i,
// depth p at base[p + i * ld]); lanes past `lanes` zero. Shared by both kernels' pack.
// This is a transpose (B of every forward product, A^T of every input gradient): four
// lanes by four depths at a time through SSE registers, 2.7-3.5x the scalar copy on a
// 200 x 2040 block (Zen 5), where the scalar one was about 5 % of an ELBO step.
template <Index W>
void packStrided(const float* base, Index ld, Index lanes, Index kc, float* panel) {
  if (lanes < W) std::fill(panel, panel + kc * W, 0.0f);
  Index i = 0;
#if defined(__SSE2__)
  const Index kc4 = kc / 4 * 4;
  for (; i + 4 <= lanes; i += 4) {
    const float* s0 = base + i * ld;
    const float* s1 = s0 + ld;
    const float* s2 = s1 + ld;
    const float* s3 = s2 + ld;
    float* out = panel + i;
    Index p = 0;
    for (; p < kc4; p += 4) {
      __m128 r0 = _mm_loadu_ps(s0 + p), r1 = _mm_loadu_ps(s1 + p);
      __m128 r2 = _mm_loadu_ps(s2 + p), r3 = _mm_loadu_ps(s3 + p);
      _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
      _mm_storeu_ps(out + p * W, r0);
      _mm_storeu_ps(out + (p + 1) * W, r1);
      _mm_storeu_ps(out + (p + 2) * W, r2);
      _mm_storeu_ps(out + (p + 3) * W, r3);
    }
    for (; p < kc; ++p) {
      out[p * W] = s0[p];
      out[p * W + 1] = s1[p];
      out[p * W + 2] = s2[p];
      out[p * W + 3] = s3[p];
    }
  }
#endif
  for (; i < lanes; ++i) {
    const float* src = base + i * ld;
    for (Index p = 0; p < kc; ++p) panel[p * W + i] = src[p];
  }
}

#if defined(__AVX2__) && defined(__FMA__)

// One column, A read in place: y (+)= A x with each element summed as the micro-kernels
// sum it (from zero, one FMA per depth in order, a block of kKc at a time, the blocks
// added to y in order), so a column alone has the bits it has inside a product of many
// (nn::gemmColumnsAsIn) without the 5 or 11 other columns of a tile. Lanes are
// independent scalars, so 8-wide AVX2 registers give the AVX-512 kernel's bits too.
template <Index kKc>
void gemvAsKernel(Index m, Index k, const float* a, Index lda, const float* x, Index x_step,
                  float* y, bool accumulate) {
  constexpr Index kChunk = 32;  // 4 accumulators of 8 rows
  for (Index p0 = 0; p0 < k; p0 += kKc) {
    const Index kc = std::min(kKc, k - p0);
    const bool overwrite = !accumulate && p0 == 0;
    for (Index r0 = 0; r0 < m; r0 += kChunk) {
      const Index rows = std::min(kChunk, m - r0);
      __m256i mask[4];
      __m256 acc[4];
      for (int v = 0; v < 4; ++v) {
        const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        const int left = static_cast<int>(std::clamp<Index>(rows - 8 * v, 0, 8));
        mask[v] = _mm256_cmpgt_epi32(_mm256_set1_epi32(left), lane);
        acc[v] = _mm256_setzero_ps();
      }
      const float* ap = a + r0 + p0 * lda;
      for (Index p = 0; p < kc; ++p, ap += lda) {
        const __m256 xp = _mm256_broadcast_ss(x + (p0 + p) * x_step);
        if (rows == kChunk) {
          for (int v = 0; v < 4; ++v)
            acc[v] = _mm256_fmadd_ps(_mm256_loadu_ps(ap + 8 * v), xp, acc[v]);
        } else {
          for (int v = 0; v < 4; ++v)
            acc[v] = _mm256_fmadd_ps(_mm256_maskload_ps(ap + 8 * v, mask[v]), xp, acc[v]);
        }
      }
      for (int v = 0; v < 4; ++v) {
        float* yv = y + r0 + 8 * v;
        __m256 out = acc[v];
        if (!overwrite) out = _mm256_add_ps(_mm256_maskload_ps(yv, mask[v]), out);
        _mm256_maskstore_ps(yv, mask[v], out);
      }
    }
  }
}

// sgemmBlocked (sgemm_blocked.h) on the micro-kernel K: tiles of K::kMr x K::kNr, blocks
// of K::kKc deep, K::kMc rows and K::kNc columns; op(A) read in place below
// K::kDirectBelowCols columns.
template <class K>
void blockedProduct(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                    const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                    bool accumulate) {
  constexpr Index kMr = K::kMr, kNr = K::kNr, kKc = K::kKc, kMc = K::kMc, kNc = K::kNc;
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {
    if (!accumulate)
      for (Index j = 0; j < n; ++j) std::fill(c + j * ldc, c + j * ldc + m, 0.0f);
    return;
  }
  if (n == 1 && !transpose_a) {
    gemvAsKernel<kKc>(m, k, a, lda, b, transpose_b ? ldb : 1, c, accumulate);
    return;
  }
  const Index kc_max = std::min(k, kKc);
  const Index mc_max = (std::min(m, kMc) + kMr - 1) / kMr * kMr;
  const Index nc_max = (std::min(n, kNc) + kNr - 1) / kNr * kNr;
  // A read in place (not packed): only where the kernel asks for it.
  const bool in_place = !transpose_a && n < K::kDirectBelowCols;
  float* block_a = blockScratch(0, in_place ? 0 : mc_max * kc_max);
  float* block_b = blockScratch(1, nc_max * kc_max);
  for (Index j0 = 0; j0 < n; j0 += kNc) {
    const Index nc = std::min(kNc, n - j0);
    for (Index p0 = 0; p0 < k; p0 += kKc) {
      const Index kc = std::min(kKc, k - p0);
      // op(B)(p0 .. p0+kc, j0 .. j0+nc) into panels of kNr columns.
      K::template pack<kNr>(transpose_b ? b + j0 + p0 * ldb : b + p0 + j0 * ldb, ldb,
                            transpose_b, nc, kc, block_b);
      for (Index i0 = 0; i0 < m; i0 += kMc) {
        const Index mc = std::min(kMc, m - i0);
        // op(A)(i0 .. i0+mc, p0 .. p0+kc) into panels of kMr rows.
        if (!in_place) {
          K::template pack<kMr>(transpose_a ? a + p0 + i0 * lda : a + i0 + p0 * lda, lda,
                                !transpose_a, mc, kc, block_a);
        }
        for (Index c0 = 0; c0 < nc; c0 += kNr) {
          const float* bp = block_b + c0 * kc;
          const Index cols = std::min(kNr, nc - c0);
          for (Index r0 = 0; r0 < mc; r0 += kMr) {
            const float* ap = in_place ? a + (i0 + r0) + p0 * lda : block_a + r0 * kc;
            K::micro(kc, ap, in_place ? lda : kMr, bp, c + (i0 + r0) + (j0 + c0) * ldc, ldc,
                     std::min(kMr, mc - r0), cols, !accumulate && p0 == 0, in_place);
          }
        }
      }
    }
  }
}

#endif  // AVX2 + FMA

}  // namespace
}  // namespace cemrl::nn::sgemm
