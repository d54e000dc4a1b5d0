#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// c = op(a) * op(b) (or c += ... with accumulate), op = transpose where asked; c must
// already have the result's shape. Why not plain Eigen: for products too large for its
// 128 KiB stack limit, Eigen mallocs and frees its packing buffers on every call
// (about every product of a 300-wide layer at batch 256). This routes those products
// to our float kernel (sgemm_blocked.h: AVX-512 or AVX2) where the build has one, else
// to Eigen's own kernel, both with packing buffers kept per thread, grown only when a
// bigger product comes, so a training step at constant shapes does not touch the heap.
// Small products and matrix-vector products go through Eigen as usual (no heap there).
// One product runs on the calling thread (threads split work above it: TaskPair).
// gemm<float> on a thread whose gemmPrecision() is Precision::Bf16 (gemm_bf16.h) rounds
// every product's operands to bf16 and accumulates in fp32 (nn::gemmBf16); the default,
// Fp32, is the path described above, unchanged.
template <typename Scalar>
void gemm(Matrix<Scalar>& c, const ConstRef<Scalar>& a, bool transpose_a,
          const ConstRef<Scalar>& b, bool transpose_b, bool accumulate);

// c = a * b with every column as gemm rounds it inside a product of `reference_cols`
// columns. Where gemm picks our float kernel for that shape, ours runs here too, even on
// one column: its columns depend only on their own column of b, never on the column count
// or position, so a few new columns of a window can be computed apart from the rest and
// give the same bits. Elsewhere (Eigen's kernel, no float kernel in the build) this is
// gemm on these columns, equal to rounding only.
template <typename Scalar>
void gemmColumnsAsIn(Matrix<Scalar>& c, const ConstRef<Scalar>& a, const ConstRef<Scalar>& b,
                     Index reference_cols);

// Whether gemmColumnsAsIn with an m x k `a` gives every column exactly (bit for bit) the
// bits it has in gemm on reference_cols columns, on this thread's gemmPrecision(): true
// where that product runs on our float kernel or on the bf16 one, false where it is
// Eigen's (double, a head under the kernel's rows, no float kernel in the build), whose
// columns are equal to rounding only. For callers that must keep a product's bits.
template <typename Scalar>
bool gemmColumnsExact(Index m, Index k, Index reference_cols);

}  // namespace cemrl::nn
