// The AVX-512 variant of our float kernel (sgemm_blocked.h; the kernel itself is
// sgemm_avx512_kernel.h, shared with its emulation test). This file alone is compiled
// with -mavx512f -mavx2 -mfma (CMakeLists.txt): it holds only this kernel, everything in
// an unnamed namespace or named *avx512*, so that no inline function that the rest of the
// build shares is compiled here with these instructions (the linker keeps one copy of
// such a function for the whole program). Reached only through sgemm_blocked.cpp's
// dispatch, after __builtin_cpu_supports said yes.
#include "cemrl/nn/sgemm_blocked.h"

#if defined(__AVX512F__) && defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>

#include "cemrl/nn/sgemm_avx512_kernel.h"
#include "cemrl/nn/sgemm_blocking.h"

namespace cemrl::nn::sgemm_avx512 {
namespace {

using Kernel = sgemm::Avx512Kernel<sgemm::Avx512Lanes>;

}  // namespace

void product_avx512(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                    const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                    bool accumulate) {
  sgemm::blockedProduct<Kernel>(m, n, k, a, lda, transpose_a, b, ldb, transpose_b, c, ldc,
                                accumulate);
}

}  // namespace cemrl::nn::sgemm_avx512

namespace cemrl::nn::sgemm {

const KernelVariant* variant_avx512() {
  using K = sgemm_avx512::Kernel;
  static const KernelVariant variant{K::kName,           K::kMinRows,        K::kMinForwardRows,
                                     K::kMinCols,        K::kDirectBelowCols, K::kMinDirectCols,
                                     &sgemm_avx512::product_avx512};
  return &variant;
}

}  // namespace cemrl::nn::sgemm

#else  // not x86-64 (the file is compiled without -mavx512f)

namespace cemrl::nn::sgemm {
const KernelVariant* variant_avx512() { return nullptr; }
}  // namespace cemrl::nn::sgemm

#endif
