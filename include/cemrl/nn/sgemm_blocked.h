#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Our float kernel of this build: "avx512" (-march=native on an AVX-512 CPU), "avx2"
// (AVX2 + FMA), or nullptr (neither: gemm<float> then uses Eigen's product).
const char* sgemmKernelName();
inline bool haveSgemmKernel() { return sgemmKernelName() != nullptr; }
// Whether an m x n x k product op(A) op(B) is faster on our kernel than on Eigen's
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
// Without either instruction set in the build it throws std::logic_error.
void sgemmBlocked(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                  const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                  bool accumulate);

}  // namespace cemrl::nn
