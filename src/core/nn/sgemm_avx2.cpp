// The AVX2 + FMA variant of our float kernel (sgemm_blocked.h). This file alone is
// compiled with -mavx2 -mfma (CMakeLists.txt): it holds only this kernel, everything in
// an unnamed namespace or named *avx2*, so that no inline function that the rest of the
// build shares is compiled here with these instructions (the linker keeps one copy of
// such a function for the whole program). Reached only through sgemm_blocked.cpp's
// dispatch, after __builtin_cpu_supports said yes.
#include "cemrl/nn/sgemm_blocked.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>

#include <algorithm>

#include "cemrl/nn/sgemm_blocking.h"

namespace cemrl::nn::sgemm_avx2 {
namespace {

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
  static constexpr Index kMinRows = 16, kMinForwardRows = 16, kMinCols = 64;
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
        sgemm::packStrided<W>(base + l0 * ld, ld, lanes, kc, panel);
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

}  // namespace

void product_avx2(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                  const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                  bool accumulate) {
  sgemm::blockedProduct<Kernel>(m, n, k, a, lda, transpose_a, b, ldb, transpose_b, c, ldc,
                                accumulate);
}

}  // namespace cemrl::nn::sgemm_avx2

namespace cemrl::nn::sgemm {

const KernelVariant* variant_avx2() {
  using K = sgemm_avx2::Kernel;
  static const KernelVariant variant{K::kName,           K::kMinRows,        K::kMinForwardRows,
                                     K::kMinCols,        K::kDirectBelowCols, K::kMinDirectCols,
                                     &sgemm_avx2::product_avx2};
  return &variant;
}

}  // namespace cemrl::nn::sgemm

#else  // not x86-64 (the file is compiled without -mavx2 -mfma)

namespace cemrl::nn::sgemm {
const KernelVariant* variant_avx2() { return nullptr; }
}  // namespace cemrl::nn::sgemm

#endif
