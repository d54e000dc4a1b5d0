// Our matrix products at fp32 against bf16 operands with fp32 accumulation (nn::gemm with
// nn::Precision::Fp32 / Bf16: what the networks get), one thread, in the same process, on
// every product of one SAC update (batch 256, 3x300 policy and twin critics) and one
// CEMRL ELBO step (T 10, batch 256, K 2, encoder 3x200, decoders 2x200), the products
// and counts of bench/learning_bench.cpp's FLOP model. Also the bf16 emulation's speed
// (what a CPU without AVX512-BF16 gets), and the share of the bf16 peak.
//
// Peak: measured on a register-only loop of independent vdpbf16ps (and of fp32 FMAs for
// comparison), and the nominal figure from the core clock, itself measured on a chain of
// dependent integer adds (one a cycle on every x86 core since the P6), times the assumed
// issue rate (printed).
//
// Usage: gemm_bf16_bench [repeats]   (default 60 timed calls per product and precision,
//        the best kept; fp32 and bf16 calls interleaved so that drift hits both alike)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "cemrl/nn/gemm.h"
#include "cemrl/nn/gemm_bf16.h"
#include "bf16_peak.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/sgemm_blocked.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define CEMRL_BENCH_X86 1
#endif

namespace {

using cemrl::nn::Index;
using Clock = std::chrono::steady_clock;
using Mat = cemrl::nn::Matrix<float>;
using Widths = std::vector<Index>;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, name = "unknown", family, model;
  while (std::getline(in, line)) {
    auto value = [&] { return line.substr(line.find(':') + 2); };
    if (line.rfind("model name", 0) == 0 && name == "unknown") name = value();
    else if (line.rfind("cpu family", 0) == 0 && family.empty()) family = value();
    else if (line.rfind("model\t", 0) == 0 && model.empty()) model = value();
  }
  return name + " (family " + family + ", model " + model + ")";
}

// Each figure below is the best of many short runs (a few ms each): on a shared machine
// a long run is preempted and reads low; a short one mostly runs alone.
constexpr int kTrials = 300;
constexpr long kIterations = 100000;

// Core clock, GHz: 40 dependent adds per iteration, one cycle each.
__attribute__((noinline)) double measuredGhz() {
#if defined(CEMRL_BENCH_X86)
  double best = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    long x = 0;
    const auto start = Clock::now();
    for (long it = 0; it < kIterations; ++it) {
      asm volatile(
          ".rept 40\n\t"
          "add $1, %0\n\t"
          ".endr"
          : "+r"(x));
    }
    const double seconds = secondsSince(start);
    if (x != kIterations * 40) std::printf(" ");
    best = std::max(best, kIterations * 40.0 / seconds * 1e-9);
  }
  return best;
#else
  return 0.0;
#endif
}

#if defined(CEMRL_BENCH_X86)
// Register-only loops: 24 independent accumulators, more than latency x ports on any
// current core. Not inlined: inside a large function GCC may keep them in memory.
__attribute__((noinline, target("avx512f"))) double fp32PeakGflops() {
  __m512 acc[24];
  for (int i = 0; i < 24; ++i) acc[i] = _mm512_set1_ps(0.001f * i);
  const __m512 a = _mm512_set1_ps(0.9999f), b = _mm512_set1_ps(1e-4f);
  double best = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    const auto start = Clock::now();
    for (long it = 0; it < kIterations; ++it) {
#pragma GCC unroll 24
      for (int i = 0; i < 24; ++i) acc[i] = _mm512_fmadd_ps(a, b, acc[i]);
    }
    best = std::max(best, kIterations * 24.0 * 16 * 2 / secondsSince(start) * 1e-9);
  }
  float sink = 0.0f;
  for (int i = 0; i < 24; ++i) sink += _mm512_cvtss_f32(acc[i]);
  if (sink == -1.0f) std::printf(" ");
  return best;
}

#endif

struct Shape {
  Index m, n, k;
  bool ta, tb;
  bool operator<(const Shape& o) const {
    return std::tie(m, n, k, ta, tb) < std::tie(o.m, o.n, o.k, o.ta, o.tb);
  }
};

// The products of one step, each shape with how many times the step runs it.
using Step = std::map<Shape, int>;

// An MLP on `batch` samples: forward W x per layer; backward dY X^T per layer and W^T dY
// per layer but the first unless first_input_grad (learning_bench's FLOP model).
void addForward(Step& step, const Widths& w, Index batch, int times) {
  for (std::size_t l = 0; l + 1 < w.size(); ++l) step[{w[l + 1], batch, w[l], false, false}] += times;
}
void addBackward(Step& step, const Widths& w, Index batch, bool first_input_grad, int times) {
  for (std::size_t l = 0; l + 1 < w.size(); ++l) {
    step[{w[l + 1], w[l], batch, false, true}] += times;
    if (l > 0 || first_input_grad) step[{w[l], batch, w[l + 1], true, false}] += times;
  }
}

Step sacStep() {
  const Index batch = 256;
  const Widths pol = {21, 300, 300, 300, 12}, q = {27, 300, 300, 300, 1};
  Step s;
  addForward(s, pol, batch, 2);         // on [s, z] and on [s', z'] (target)
  addBackward(s, pol, batch, false, 1);
  addForward(s, q, batch, 6);           // actor loss, target critics, critics on the batch
  addBackward(s, q, batch, true, 2);    // input grads to a~pi
  addBackward(s, q, batch, false, 2);
  return s;
}

Step elboStep() {
  const Widths enc = {47, 200, 200, 200, 6}, dec_s = {27, 200, 200, 20}, dec_r = {27, 200, 200, 1};
  Step s;
  addForward(s, enc, 2560, 1);  // T * B transitions
  addBackward(s, enc, 2560, false, 1);
  for (const Widths* dec : {&dec_s, &dec_r}) {
    addForward(s, *dec, 512, 1);  // K * B
    addBackward(s, *dec, 512, true, 1);
  }
  return s;
}

struct Timing {
  double fp32 = 0, bf16 = 0, emulated = 0;  // best seconds per call
};

Timing timeShape(const Shape& s, int repeats, std::mt19937_64& rng) {
  Mat a = s.ta ? Mat(s.k, s.m) : Mat(s.m, s.k);
  Mat b = s.tb ? Mat(s.n, s.k) : Mat(s.k, s.n);
  cemrl::nn::fillNormal(a, rng);
  cemrl::nn::fillNormal(b, rng);
  Mat c(s.m, s.n);
  Timing t{1e30, 1e30, 1e30};
  auto once = [&](cemrl::nn::Precision p) {
    cemrl::nn::ScopedGemmPrecision scope(p);
    const auto start = Clock::now();
    cemrl::nn::gemm<float>(c, a, s.ta, b, s.tb, false);
    return secondsSince(start);
  };
  once(cemrl::nn::Precision::Fp32);  // buffers grown, caches warm
  once(cemrl::nn::Precision::Bf16);
  for (int r = 0; r < repeats; ++r) {
    t.fp32 = std::min(t.fp32, once(cemrl::nn::Precision::Fp32));
    t.bf16 = std::min(t.bf16, once(cemrl::nn::Precision::Bf16));
  }
  for (int r = 0; r < std::max(1, repeats / 10); ++r) {
    const auto start = Clock::now();
    cemrl::nn::gemmBf16(s.m, s.n, s.k, a.data(), a.outerStride(), s.ta, b.data(),
                        b.outerStride(), s.tb, c.data(), c.outerStride(), false,
                        cemrl::nn::Bf16Kernel::Emulated);
    t.emulated = std::min(t.emulated, secondsSince(start));
  }
  return t;
}

void runStep(const char* title, const Step& step, int repeats, double peak,
             std::mt19937_64& rng) {
  std::printf("\n%s\n", title);
  std::printf("%-24s %5s %9s %9s %9s %6s %7s %9s\n", "product m x n x k", "count", "fp32",
              "bf16", "emulated", "ratio", "%peak", "MFLOP");
  double total_fp32 = 0, total_bf16 = 0, total_emulated = 0, total_flop = 0;
  for (const auto& [s, count] : step) {
    const Timing t = timeShape(s, repeats, rng);
    const double flop = 2.0 * s.m * s.n * s.k;
    char name[64];
    std::snprintf(name, sizeof name, "%ldx%ldx%ld %s", static_cast<long>(s.m),
                  static_cast<long>(s.n), static_cast<long>(s.k),
                  s.ta ? "A^T B" : s.tb ? "A B^T" : "A B");
    const double bf16 = flop / t.bf16 * 1e-9;
    std::printf("%-24s %5d %9.1f %9.1f %9.1f %6.2f %6.0f%% %9.2f\n", name, count,
                flop / t.fp32 * 1e-9, bf16, flop / t.emulated * 1e-9, t.fp32 / t.bf16,
                peak > 0 ? 100.0 * bf16 / peak : 0.0, count * flop * 1e-6);
    total_fp32 += count * t.fp32;
    total_bf16 += count * t.bf16;
    total_emulated += count * t.emulated;
    total_flop += count * flop;
  }
  const double bf16 = total_flop / total_bf16 * 1e-9;
  std::printf("%-24s %5s %9.1f %9.1f %9.1f %6.2f %6.0f%% %9.2f\n", "whole step (sum)", "",
              total_fp32 > 0 ? total_flop / total_fp32 * 1e-9 : 0.0, bf16,
              total_flop / total_emulated * 1e-9, total_fp32 / total_bf16,
              peak > 0 ? 100.0 * bf16 / peak : 0.0, total_flop * 1e-6);
  std::printf("products per step: fp32 %.2f ms, bf16 %.2f ms, bf16 emulated %.2f ms\n",
              total_fp32 * 1e3, total_bf16 * 1e3, total_emulated * 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 60;
  if (argc > 1) {
    char* end = nullptr;
    const long parsed = std::strtol(argv[1], &end, 10);
    if (end == argv[1] || *end != '\0' || parsed < 1 || parsed > 100000) {
      std::fprintf(stderr, "usage: %s [repeats]   (repeats: 1 to 100000, got '%s')\n", argv[0],
                   argv[1]);
      return 2;
    }
    repeats = static_cast<int>(parsed);
  }
  std::printf("CPU: %s\n", cpuModel().c_str());
  const char* fp32_kernel = cemrl::nn::sgemmKernelName();
  std::printf("fp32 products: %s kernel where it pays, Eigen's elsewhere; bf16 products: %s\n",
              fp32_kernel ? fp32_kernel : "no", cemrl::nn::bf16KernelName());
  double peak = 0.0;
  const double ghz = measuredGhz();
#if defined(CEMRL_BENCH_X86)
  if (__builtin_cpu_supports("avx512f")) {
    const double fp32 = fp32PeakGflops();
    std::printf("core clock %.2f GHz (dependent adds); fp32 FMA register loop %.0f GFLOP/s "
                "(%.0f FLOP/cycle)\n",
                ghz, fp32, fp32 / ghz);
  }
  if (cemrl::nn::haveBf16Hardware()) {
    const double measured = cemrl_bench::bf16PeakGflops();
    // Assumption: two 512-bit vdpbf16ps a cycle, Zen 5's two 512-bit FMA pipes (the same
    // two that give the fp32 loop 64 FLOP a cycle), each 16 lanes x 2 bf16 multiply-adds =
    // 64 FLOP. Other cores may issue fewer; the register loop says what this one does.
    const double nominal = ghz * 2 * 16 * 2 * 2;
    std::printf("bf16 peak: vdpbf16ps register loop %.0f GFLOP/s (%.0f FLOP/cycle); nominal "
                "%.0f GFLOP/s = %.2f GHz x 2 instr/cycle x 16 lanes x 2 MACs x 2 FLOP\n",
                measured, measured / ghz, nominal, ghz);
    peak = measured;
    std::printf("%%peak below is against the measured register loop\n");
  }
#endif
  std::printf("GFLOP/s per product (best of %d calls, one thread); ratio = fp32 time / bf16 time\n",
              repeats);
  std::mt19937_64 rng(1);
  runStep("SAC update (batch 256, policy 21-300-300-300-12, twin critics 27-300-300-300-1)",
          sacStep(), repeats, peak, rng);
  runStep("ELBO step (T 10 x B 256 = 2560 transitions, K 2, encoder 47-3x200-6, decoders "
          "27-2x200-20/1 on 512)",
          elboStep(), repeats, peak, rng);
  return 0;
}
