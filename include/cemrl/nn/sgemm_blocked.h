#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// The variants of our float kernel. Each is compiled for its instruction set in its own
// file (sgemm_avx2.cpp, sgemm_avx512.cpp, with -mavx2 -mfma / -mavx512f), the rest of the
// build for baseline x86-64 (CMakeLists.txt, CEMRL_NATIVE); Auto is the best one that this
// CPU runs, picked once at the first call from __builtin_cpu_supports.
enum class SgemmKernel {
  Auto,
  Avx2,    // AVX2 + FMA: 16 x 6 register tiles
  Avx512,  // AVX-512F (+ FMA): 32 x 12 register tiles
};

// Auto's kernel on this CPU: "avx512", "avx2", or nullptr (neither: gemm<float> then uses
// Eigen's product).
const char* sgemmKernelName();
inline bool haveSgemmKernel() { return sgemmKernelName() != nullptr; }
// Whether this build has `kernel` and this CPU (and OS) runs it; Auto: any of them.
bool haveSgemmKernel(SgemmKernel kernel);
// Whether an m x n x k product op(A) op(B) is faster on Auto's kernel than on Eigen's
// (false without one).
bool sgemmKernelPays(Index m, Index n, Index k, bool transpose_a, bool transpose_b);

// C += op(A) * op(B), or C = with accumulate false (C is then only written); all
// column-major: C is m x n (leading dimension ldc), op(A) m x k, op(B) k x n, op(X) =
// X^T where asked (then X is stored k x m, n x k). Why our own kernel: Eigen 3.4's float
// kernel keeps 12 of the 32 AVX-512 registers as accumulators (3 x 4 tile) and reaches
// about half of a core's FMA peak on our shapes, and with AVX2 its packing and blocking
// leave it at about half of the peak too. Ours: register tiles of 32 x 12 (AVX-512, 24
// accumulators) or 16 x 6 (AVX2, 12 of 16 registers) over packed panels, blocked as BLIS
// does (B block in L3, A block in L2, a B micro-panel in L1), packing buffers per thread.
// Both variants give the same bits: each element is summed from zero, one FMA per depth
// in order, a block of 256 depths at a time, the blocks added to C in order.
// `kernel` other than Auto (the tests' hook) runs that variant; it, or Auto where the CPU
// runs neither, throws std::logic_error where haveSgemmKernel(kernel) is false.
void sgemmBlocked(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                  const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                  bool accumulate, SgemmKernel kernel = SgemmKernel::Auto);

namespace sgemm {

// One variant as its own file compiles it: its name, the smallest products worth its
// packing (sgemmKernelPays), and its product (sgemmBlocked's arguments).
struct KernelVariant {
  const char* name;
  Index min_rows, min_forward_rows, min_cols;
  Index direct_below_cols, min_direct_cols;
  void (*product)(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                  const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                  bool accumulate);
};

// Defined in the variants' files; nullptr where the build has no such variant (not
// x86-64). Only these and the functions inside those files carry the instructions
// beyond baseline x86-64: their names say avx2 / avx512 (scripts/check_isa.sh).
const KernelVariant* variant_avx2();
const KernelVariant* variant_avx512();

}  // namespace sgemm
}  // namespace cemrl::nn
