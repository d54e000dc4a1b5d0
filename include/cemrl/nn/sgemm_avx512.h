#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Whether this build has the AVX-512 float kernel below (-march=native on an AVX-512
// CPU); gemm<float> uses it then, and Eigen's product otherwise.
bool haveSgemmAvx512();

// C += op(A) * op(B), or C = with accumulate false (C is then only written); all
// column-major: C is m x n (leading dimension ldc), op(A) m x k, op(B) k x n, op(X) =
// X^T where asked (then X is stored k x m, n x k). Why our own
// kernel: Eigen 3.4's float kernel keeps 12 of the 32 AVX-512 registers as accumulators
// (3 x 4 tile) and reaches about half of a core's FMA peak on our shapes; this one is a
// 32 x 12 tile (24 accumulators) over packed panels, blocked as BLIS does (B block in L3,
// A block in L2, a B micro-panel in L1), with packing buffers kept per thread.
// Without AVX-512 in the build it throws std::logic_error.
void sgemmAvx512(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                 const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                 bool accumulate);

}  // namespace cemrl::nn
