#pragma once

// The AVX-512 micro-kernel of our float product, written over its 16-float lane
// operations (`Lanes`): in sgemm_avx512.cpp the intrinsics (Avx512Lanes), in the tests an
// emulation with the same semantics (fused multiply-add, masked loads that read nothing
// past their mask), so that its tiles, tails and masks run, under the sanitizers too, on
// the AVX2 machines we test on. Lanes supplies `Vec` and static zero, load, loadMasked
// (masked-off lanes zero), store, storeMasked, broadcast, fmadd (a * b + c, one rounding)
// and add.

#include <algorithm>
#include <cstdint>

#include "cemrl/nn/sgemm_blocking.h"
#include "cemrl/nn/types.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace cemrl::nn::sgemm {
// Unnamed: each file gets its own copy, built with its own instruction set (as in
// sgemm_blocking.h).
namespace {

// Lane i of a 16-lane operation is on where bit i is set (__mmask16's layout).
using Mask16 = std::uint16_t;

// 32 x 12 register tile: two 16-float registers per column, 24 accumulators of 32.
template <class Lanes>
struct Avx512Kernel {
  using Vec = typename Lanes::Vec;
  static constexpr const char* kName = "avx512";
  static constexpr Index kMr = 32;    // rows of a micro-tile
  static constexpr Index kNr = 12;    // columns of a micro-tile
  static constexpr Index kKc = 256;   // depth of a block (B micro-panel 12 KiB, L1)
  static constexpr Index kMc = 128;   // rows of the packed A block (128 KiB, L2)
  static constexpr Index kNc = 2040;  // columns of the packed B block (a multiple of kNr)
  // Smallest products worth packing (below: Eigen's product), measured on Zen 5
  // (bench/gemm_bench): under 6 rows Eigen's is faster (0.5-0.6x at 2 rows); a layer's
  // forward product (neither operand transposed) wastes most of the 32-row tile on a
  // head's 2-24 rows, 0.2-0.86x Eigen's, where its weight gradient (B transposed, the
  // depth a batch) still wins from 6 rows on (1.0-1.45x). No column limit: 0.6x at 2-4
  // columns, but a belief window's hidden products must take this kernel to give the
  // incremental tick the whole window's bits (nn::gemmColumnsAsIn).
  static constexpr Index kMinRows = 6, kMinForwardRows = 32, kMinCols = 1;
  static constexpr Index kDirectBelowCols = 0, kMinDirectCols = 1;  // A always packed

  static Mask16 rowMask(Index rows) {
    return rows >= 16 ? Mask16(0xFFFF) : Mask16((1u << rows) - 1u);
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
        Mask16 in[kVectors], out[kVectors];
        for (Index v = 0; v < kVectors; ++v) {
          in[v] = rowMask(std::max<Index>(lanes - 16 * v, 0));
          out[v] = rowMask(W - 16 * v);
        }
        for (Index p = 0; p < kc; ++p) {
          const float* src = base + l0 + p * ld;
          for (Index v = 0; v < kVectors; ++v) {
            Lanes::storeMasked(panel + p * W + 16 * v, out[v],
                               Lanes::loadMasked(in[v], src + 16 * v));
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
    Vec lo[kNr], hi[kNr];
#pragma GCC unroll 12
    for (int j = 0; j < kNr; ++j) lo[j] = hi[j] = Lanes::zero();
    for (Index p = 0; p < kc; ++p) {
      const Vec a0 = Lanes::load(ap);
      const Vec a1 = Lanes::load(ap + 16);
#pragma GCC unroll 12
      for (int j = 0; j < kNr; ++j) {
        const Vec bj = Lanes::broadcast(bp[j]);
        lo[j] = Lanes::fmadd(a0, bj, lo[j]);
        hi[j] = Lanes::fmadd(a1, bj, hi[j]);
      }
      ap += a_step;
      bp += kNr;
    }
    const Mask16 m0 = rowMask(rows), m1 = rowMask(std::max<Index>(rows - 16, 0));
    // Unrolled with constant indices: a runtime index into lo/hi would keep the
    // accumulators in memory.
#pragma GCC unroll 12
    for (int j = 0; j < kNr; ++j) {
      if (j >= cols) break;
      float* cj = c + j * ldc;
      if (overwrite) {
        Lanes::storeMasked(cj, m0, lo[j]);
        if (m1) Lanes::storeMasked(cj + 16, m1, hi[j]);
      } else if (rows == kMr) {
        Lanes::store(cj, Lanes::add(Lanes::load(cj), lo[j]));
        Lanes::store(cj + 16, Lanes::add(Lanes::load(cj + 16), hi[j]));
      } else {
        Lanes::storeMasked(cj, m0, Lanes::add(Lanes::loadMasked(m0, cj), lo[j]));
        if (m1) {
          Lanes::storeMasked(cj + 16, m1, Lanes::add(Lanes::loadMasked(m1, cj + 16), hi[j]));
        }
      }
    }
  }
};

#if defined(__AVX512F__)
// The kernel's lane operations on AVX-512 registers.
struct Avx512Lanes {
  using Vec = __m512;
  static Vec zero() { return _mm512_setzero_ps(); }
  static Vec load(const float* p) { return _mm512_loadu_ps(p); }
  static Vec loadMasked(Mask16 m, const float* p) { return _mm512_maskz_loadu_ps(m, p); }
  static void store(float* p, Vec v) { _mm512_storeu_ps(p, v); }
  static void storeMasked(float* p, Mask16 m, Vec v) { _mm512_mask_storeu_ps(p, m, v); }
  static Vec broadcast(float x) { return _mm512_set1_ps(x); }
  static Vec fmadd(Vec a, Vec b, Vec c) { return _mm512_fmadd_ps(a, b, c); }
  static Vec add(Vec a, Vec b) { return _mm512_add_ps(a, b); }
};
#endif

}  // namespace
}  // namespace cemrl::nn::sgemm
