#include "cemrl/nn/sgemm_blocked.h"

#include "cemrl/nn/packing_scratch.h"

#include <algorithm>
#include <stdexcept>

#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
#define CEMRL_SGEMM_KERNEL 1
#include <immintrin.h>
#endif

namespace cemrl::nn {

#if defined(CEMRL_SGEMM_KERNEL)

namespace {

// One panel (W lanes x kc depth, lane index fastest) from lanes that are strided (lane i,
// depth p at base[p + i * ld]); lanes past `lanes` zero. Shared by both kernels' pack.
template <Index W>
void packStrided(const float* base, Index ld, Index lanes, Index kc, float* panel) {
  if (lanes < W) std::fill(panel, panel + kc * W, 0.0f);
  for (Index i = 0; i < lanes; ++i) {
    const float* src = base + i * ld;
    for (Index p = 0; p < kc; ++p) panel[p * W + i] = src[p];
  }
}

#if defined(__AVX512F__)

// 32 x 12 register tile: two 16-float registers per column, 24 accumulators of 32.
struct Kernel {
  static constexpr const char* kName = "avx512";
  static constexpr Index kMr = 32;    // rows of a micro-tile
  static constexpr Index kNr = 12;    // columns of a micro-tile
  static constexpr Index kKc = 256;   // depth of a block (B micro-panel 12 KiB, L1)
  static constexpr Index kMc = 128;   // rows of the packed A block (128 KiB, L2)
  static constexpr Index kNc = 2040;  // columns of the packed B block (a multiple of kNr)
  // Smallest products worth packing (below: Eigen's product); measured on Zen 5 with every
  // shape through this kernel, so no limit.
  static constexpr Index kMinRows = 1, kMinCols = 1;
  static constexpr Index kDirectBelowCols = 0, kMinDirectCols = 1;  // A always packed

  static __mmask16 rowMask(Index rows) {
    return rows >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << rows) - 1u);
  }

  // Packs `count` lanes (rows of op(A) or columns of op(B)) x kc depth into panels of W
  // lanes, each kc x W with the lane index fastest, lanes past `count` zero. Element
  // (lane i, depth p) is at base[i + p * ld] when lanes_contiguous, else base[p + i * ld].
  template <Index W>
  static void pack(const float* base, Index ld, bool lanes_contiguous, Index count, Index kc,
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
        packStrided<W>(base + l0 * ld, ld, lanes, kc, panel);
      }
    }
  }

  // C tile (rows x cols valid) += packed A panel (kc x kMr) * packed B panel (kc x kNr),
  // or = with overwrite (C is then not read).
  static void micro(Index kc, const float* ap, Index a_step, const float* bp, float* c,
                    Index ldc, Index rows, Index cols, bool overwrite, bool /*in_place*/) {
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
      ap += a_step;
      bp += kNr;
    }
    const __mmask16 m0 = rowMask(rows), m1 = rowMask(std::max<Index>(rows - 16, 0));
    // Unrolled with constant indices: see the AVX2 kernel's store loop.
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
};

#else  // AVX2 + FMA

// 16 x 6 register tile: two 8-float registers per column, 12 accumulators of 16 (the
// rest: the two A vectors and one broadcast B value).
struct Kernel {
  static constexpr const char* kName = "avx2";
  static constexpr Index kMr = 16;
  static constexpr Index kNr = 6;
  static constexpr Index kKc = 256;   // A micro-panel 16 KiB + B micro-panel 6 KiB in L1
  static constexpr Index kMc = 128;   // packed A block 128 KiB (L2)
  static constexpr Index kNc = 2040;  // a multiple of kNr
  // Below these, packing costs more than the tile gains (Zen 2, 200-wide layers: 0.6x
  // Eigen at 10 columns, 0.8x at 32, even at 64; a 6-row head 0.7x), so Eigen's product.
  static constexpr Index kMinRows = 16, kMinCols = 64;
  // Below this many columns op(A) = A is read in place, not packed (its columns hold a
  // tile's rows contiguously): packing a 200 x 200 weight matrix cost more than
  // multiplying it by a belief tick's 10 columns, and even at 128-256 columns the packed
  // copy was slower (Zen 2: 78-87 against 88-91 GFLOP/s); at 2560 columns packing wins.
  static constexpr Index kDirectBelowCols = 1024;
  static constexpr Index kMinDirectCols = 2;

  // Lanes 0 .. n-1 of 8 set (n clamped to [0, 8]): AVX2's masked loads and stores.
  static __m256i laneMask(Index n) {
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    return _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(std::clamp<Index>(n, 0, 8))),
                              lane);
  }

  // As the AVX-512 kernel's pack.
  template <Index W>
  static void pack(const float* base, Index ld, bool lanes_contiguous, Index count, Index kc,
                   float* dst) {
    constexpr Index kVectors = (W + 7) / 8;
    for (Index l0 = 0; l0 < count; l0 += W) {
      const Index lanes = std::min(W, count - l0);
      float* panel = dst + l0 * kc;
      if (lanes_contiguous) {
        // Masked loads (never past the matrix), plain stores: a masked store is slow on
        // Zen 2 (it was 12 % of an ELBO step). A panel row narrower than a vector (W = 6)
        // is stored 8 wide, its last two floats overwritten by the next row; only each
        // panel's last row is stored masked, so nothing lands past the panel.
        __m256i in[kVectors];
        for (Index v = 0; v < kVectors; ++v) in[v] = laneMask(lanes - 8 * v);
        for (Index p = 0; p < kc; ++p) {
          const float* src = base + l0 + p * ld;
          for (Index v = 0; v < kVectors; ++v) {
            const __m256 x = _mm256_maskload_ps(src + 8 * v, in[v]);
            float* out = panel + p * W + 8 * v;
            if (W % 8 == 0 || p + 1 < kc) {
              _mm256_storeu_ps(out, x);
            } else {
              _mm256_maskstore_ps(out, laneMask(W - 8 * v), x);
            }
          }
        }
      } else {
        packStrided<W>(base + l0 * ld, ld, lanes, kc, panel);
      }
    }
  }

  // a_step: floats from one depth of the A panel to the next (kMr packed, lda in place).
  // In place, a tile with fewer than kMr rows loads A masked (never past the matrix).
  static void micro(Index kc, const float* ap, Index a_step, const float* bp, float* c,
                    Index ldc, Index rows, Index cols, bool overwrite, bool in_place) {
    if (in_place && rows < kMr) {
      microTile<true>(kc, ap, a_step, bp, c, ldc, rows, cols, overwrite);
    } else {
      microTile<false>(kc, ap, a_step, bp, c, ldc, rows, cols, overwrite);
    }
  }

  template <bool kMaskedA>
  static void microTile(Index kc, const float* ap, Index a_step, const float* bp, float* c,
                        Index ldc, Index rows, Index cols, bool overwrite) {
    const __m256i m0 = laneMask(rows), m1 = laneMask(rows - 8);
    __m256 lo[kNr], hi[kNr];
#pragma GCC unroll 6
    for (int j = 0; j < kNr; ++j) lo[j] = hi[j] = _mm256_setzero_ps();
    for (Index p = 0; p < kc; ++p) {
      const __m256 a0 = kMaskedA ? _mm256_maskload_ps(ap, m0) : _mm256_loadu_ps(ap);
      const __m256 a1 = kMaskedA ? _mm256_maskload_ps(ap + 8, m1) : _mm256_loadu_ps(ap + 8);
#pragma GCC unroll 6
      for (int j = 0; j < kNr; ++j) {
        const __m256 bj = _mm256_broadcast_ss(bp + j);
        lo[j] = _mm256_fmadd_ps(a0, bj, lo[j]);
        hi[j] = _mm256_fmadd_ps(a1, bj, hi[j]);
      }
      ap += a_step;
      bp += kNr;
    }
    // Loops over j unrolled with constant indices: a runtime index into lo/hi would keep
    // the accumulators in memory (GCC stored all 12 to the stack on every depth step).
    if (rows == kMr) {
#pragma GCC unroll 6
      for (int j = 0; j < kNr; ++j) {
        if (j >= cols) break;
        float* cj = c + j * ldc;
        if (overwrite) {
          _mm256_storeu_ps(cj, lo[j]);
          _mm256_storeu_ps(cj + 8, hi[j]);
        } else {
          _mm256_storeu_ps(cj, _mm256_add_ps(_mm256_loadu_ps(cj), lo[j]));
          _mm256_storeu_ps(cj + 8, _mm256_add_ps(_mm256_loadu_ps(cj + 8), hi[j]));
        }
      }
      return;
    }
#pragma GCC unroll 6
    for (int j = 0; j < kNr; ++j) {
      if (j >= cols) break;
      float* cj = c + j * ldc;
      __m256 v0 = lo[j], v1 = hi[j];
      if (!overwrite) {
        v0 = _mm256_add_ps(_mm256_maskload_ps(cj, m0), v0);
        v1 = _mm256_add_ps(_mm256_maskload_ps(cj + 8, m1), v1);
      }
      _mm256_maskstore_ps(cj, m0, v0);
      _mm256_maskstore_ps(cj + 8, m1, v1);
    }
  }
};

#endif

// op(A)(i0 .. i0+mc, p0 .. p0+kc) into panels of kMr rows.
void packA(const float* a, Index lda, bool transpose, Index i0, Index mc, Index p0, Index kc,
           float* dst) {
  Kernel::pack<Kernel::kMr>(transpose ? a + p0 + i0 * lda : a + i0 + p0 * lda, lda, !transpose,
                            mc, kc, dst);
}

// op(B)(p0 .. p0+kc, j0 .. j0+nc) into panels of kNr columns.
void packB(const float* b, Index ldb, bool transpose, Index p0, Index kc, Index j0, Index nc,
           float* dst) {
  Kernel::pack<Kernel::kNr>(transpose ? b + j0 + p0 * ldb : b + p0 + j0 * ldb, ldb, transpose,
                            nc, kc, dst);
}

// One column, A read in place: y (+)= A x with each element summed as the micro-kernels
// sum it (from zero, one FMA per depth in order, a block of kKc at a time, the blocks
// added to y in order), so a column alone has the bits it has inside a product of many
// (nn::gemmColumnsAsIn) without the 5 or 11 other columns of a tile. Lanes are
// independent scalars, so 8-wide AVX2 registers give the AVX-512 kernel's bits too.
void gemvAsKernel(Index m, Index k, const float* a, Index lda, const float* x, Index x_step,
                  float* y, bool accumulate) {
  constexpr Index kKc = Kernel::kKc, kChunk = 32;  // 4 accumulators of 8 rows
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

}  // namespace

const char* sgemmKernelName() { return Kernel::kName; }

bool sgemmKernelPays(Index m, Index n, Index, bool transpose_a) {
  if (m < Kernel::kMinRows) return false;
  if (!transpose_a && n < Kernel::kDirectBelowCols) return n >= Kernel::kMinDirectCols;
  return n >= Kernel::kMinCols;
}

void sgemmBlocked(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                  const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                  bool accumulate) {
  constexpr Index kMr = Kernel::kMr, kNr = Kernel::kNr, kKc = Kernel::kKc, kMc = Kernel::kMc,
                  kNc = Kernel::kNc;
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {
    if (!accumulate)
      for (Index j = 0; j < n; ++j) std::fill(c + j * ldc, c + j * ldc + m, 0.0f);
    return;
  }
  if (n == 1 && !transpose_a) {
    gemvAsKernel(m, k, a, lda, b, transpose_b ? ldb : 1, c, accumulate);
    return;
  }
  const Index kc_max = std::min(k, kKc);
  const Index mc_max = (std::min(m, kMc) + kMr - 1) / kMr * kMr;
  const Index nc_max = (std::min(n, kNc) + kNr - 1) / kNr * kNr;
  // A read in place (not packed): only where the kernel asks for it.
  const bool in_place = !transpose_a && n < Kernel::kDirectBelowCols;
  float* block_a = packingScratch<float>(0, in_place ? 0 : mc_max * kc_max);
  float* block_b = packingScratch<float>(1, nc_max * kc_max);
  for (Index j0 = 0; j0 < n; j0 += kNc) {
    const Index nc = std::min(kNc, n - j0);
    for (Index p0 = 0; p0 < k; p0 += kKc) {
      const Index kc = std::min(kKc, k - p0);
      packB(b, ldb, transpose_b, p0, kc, j0, nc, block_b);
      for (Index i0 = 0; i0 < m; i0 += kMc) {
        const Index mc = std::min(kMc, m - i0);
        if (!in_place) packA(a, lda, transpose_a, i0, mc, p0, kc, block_a);
        for (Index c0 = 0; c0 < nc; c0 += kNr) {
          const float* bp = block_b + c0 * kc;
          const Index cols = std::min(kNr, nc - c0);
          for (Index r0 = 0; r0 < mc; r0 += kMr) {
            const float* ap = in_place ? a + (i0 + r0) + p0 * lda : block_a + r0 * kc;
            Kernel::micro(kc, ap, in_place ? lda : kMr, bp, c + (i0 + r0) + (j0 + c0) * ldc,
                          ldc, std::min(kMr, mc - r0), cols, !accumulate && p0 == 0, in_place);
          }
        }
      }
    }
  }
}

#else

const char* sgemmKernelName() { return nullptr; }

bool sgemmKernelPays(Index, Index, Index, bool) { return false; }

void sgemmBlocked(Index, Index, Index, const float*, Index, bool, const float*, Index, bool,
                  float*, Index, bool) {
  throw std::logic_error("sgemmBlocked: this build has neither AVX-512 nor AVX2 with FMA");
}

#endif

}  // namespace cemrl::nn
