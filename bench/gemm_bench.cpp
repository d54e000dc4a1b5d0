// Our float matrix-product kernel (nn::sgemmBlocked: AVX-512 or AVX2) against Eigen's
// product on the layer shapes of our networks, in the same run, and what nn::gemm (which
// picks between them per shape) gets. GFLOP/s are best-of-N wall times; the ratio is
// Eigen's time / ours (> 1: ours faster).
//
// Usage: gemm_bench [repeats]   (default 200 per shape)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "cemrl/nn/gemm.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/sgemm_blocked.h"

namespace {

using cemrl::nn::Index;
using Mat = cemrl::nn::Matrix<float>;

template <typename F>
double bestSeconds(F f, int repeats) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

struct Shape {
  const char* what;
  Index m, n, k;
  bool transpose_a, transpose_b;
};

// Forward W x, weight gradient dY X^T and input gradient W^T dY of our layers: the
// encoder's over B x T = 2560 transitions, SAC's at batch 256, a belief tick's 10 and
// 32 context transitions, the small heads.
constexpr Shape kShapes[] = {
    {"encoder forward 200x200, 2560 cols", 200, 2560, 200, false, false},
    {"encoder weight grad 200x200", 200, 200, 2560, false, true},
    {"encoder input grad 200x200", 200, 2560, 200, true, false},
    {"encoder first layer 47->200", 200, 2560, 47, false, false},
    {"SAC forward 300x300, batch 256", 300, 256, 300, false, false},
    {"SAC weight grad 300x300", 300, 300, 256, false, true},
    {"SAC input grad 300x300", 300, 256, 300, true, false},
    {"belief tick T=10, 200x200", 200, 10, 200, false, false},
    {"belief tick T=32, 200x200", 200, 32, 200, false, false},
    {"encoder head 200->6, 2560 cols", 6, 2560, 200, false, false},
    {"encoder head weight grad 6x200", 6, 200, 2560, false, true},
    {"SAC policy head 300->12, batch 256", 12, 256, 300, false, false},
    {"SAC policy head weight grad 12x300", 12, 300, 256, false, true},
};

}  // namespace

int main(int argc, char** argv) {
  int repeats = 200;
  if (argc > 1) {
    char* end = nullptr;
    const long parsed = std::strtol(argv[1], &end, 10);
    if (end == argv[1] || *end != '\0' || parsed < 1 || parsed > 1000000) {
      std::fprintf(stderr, "usage: %s [repeats]   (repeats: 1 to 1000000, got '%s')\n", argv[0],
                   argv[1]);
      return 2;
    }
    repeats = static_cast<int>(parsed);
  }
  const char* kernel = cemrl::nn::sgemmKernelName();
  std::printf("our float kernel: %s\n", kernel ? kernel : "none in this build (Eigen's only)");
  std::printf("%-38s %10s %10s %10s %7s\n", "product (m x n x k)", "ours", "Eigen", "gemm",
              "ratio");
  std::mt19937_64 rng(1);
  for (const Shape& s : kShapes) {
    Mat a = s.transpose_a ? Mat(s.k, s.m) : Mat(s.m, s.k);
    Mat b = s.transpose_b ? Mat(s.n, s.k) : Mat(s.k, s.n);
    cemrl::nn::fillNormal(a, rng);
    cemrl::nn::fillNormal(b, rng);
    Mat c(s.m, s.n), c_eigen(s.m, s.n);
    const double gflop = 2.0 * s.m * s.n * s.k * 1e-9;
    double ours = 0.0;
    if (kernel) {
      ours = gflop / bestSeconds([&] {
        cemrl::nn::sgemmBlocked(s.m, s.n, s.k, a.data(), a.outerStride(), s.transpose_a,
                                b.data(), b.outerStride(), s.transpose_b, c.data(),
                                c.outerStride(), false);
      }, repeats);
    }
    const double eigen = gflop / bestSeconds([&] {
      if (s.transpose_a) c_eigen.noalias() = a.transpose() * b;
      else if (s.transpose_b) c_eigen.noalias() = a * b.transpose();
      else c_eigen.noalias() = a * b;
    }, repeats);
    const double routed = gflop / bestSeconds([&] {
      cemrl::nn::gemm<float>(c, a, s.transpose_a, b, s.transpose_b, false);
    }, repeats);
    const float diff = (c - c_eigen).cwiseAbs().maxCoeff();
    if (!(diff < 1e-3f)) {
      std::fprintf(stderr, "%s: results differ by %g\n", s.what, diff);
      return 1;
    }
    std::printf("%-38s %10.1f %10.1f %10.1f %7.2f\n", s.what, ours, eigen, routed,
                ours > 0 ? ours / eigen : 0.0);
  }
  std::printf("GFLOP/s, best of %d; ratio = ours / Eigen (> 1: ours faster); gemm is what\n"
              "the networks get (ours where it pays, Eigen's otherwise)\n",
              repeats);
  return 0;
}
