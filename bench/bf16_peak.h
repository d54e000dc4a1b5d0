#pragma once
// One core's bf16 dot-product peak, shared by gemm_bf16_bench and learning_bench so that
// their shares of peak agree: a register-only loop of 24 independent vdpbf16ps, the best
// of 300 short trials (a few ms each: on a shared machine a long run is preempted and
// reads low). Call only where cemrl::nn::haveBf16Hardware(); built for the instruction by
// attribute, so the rest of a bench needs no -m flag.

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#define CEMRL_HAVE_BF16_PEAK 1

namespace cemrl_bench {

__attribute__((noinline, target("avx512bf16,avx512f,avx512bw,avx512vl"))) inline double
bf16PeakGflops() {
  constexpr int kTrials = 300;
  constexpr long kIterations = 100000;
  using Clock = std::chrono::steady_clock;
  __m512 acc[24];
  for (int i = 0; i < 24; ++i) acc[i] = _mm512_set1_ps(0.001f * i);
  const __m512bh a = _mm512_cvtne2ps_pbh(_mm512_set1_ps(0.5f), _mm512_set1_ps(0.25f));
  const __m512bh b = _mm512_cvtne2ps_pbh(_mm512_set1_ps(1e-4f), _mm512_set1_ps(2e-4f));
  double best = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    const auto start = Clock::now();
    for (long it = 0; it < kIterations; ++it) {
#pragma GCC unroll 24
      for (int i = 0; i < 24; ++i) acc[i] = _mm512_dpbf16_ps(acc[i], a, b);
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    // 16 lanes x 2 multiply-adds x 2 FLOP per instruction.
    best = std::max(best, kIterations * 24.0 * 16 * 2 * 2 / seconds * 1e-9);
  }
  float sink = 0.0f;
  for (int i = 0; i < 24; ++i) sink += _mm512_cvtss_f32(acc[i]);
  if (sink == -1.0f) std::printf(" ");
  return best;
}

}  // namespace cemrl_bench

#endif
