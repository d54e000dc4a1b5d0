// The dispatch of our float kernel (sgemm_blocked.h). This file is compiled at the build's
// baseline (x86-64 by default): it picks, once, the best variant that this CPU runs; the
// variants live in sgemm_avx2.cpp and sgemm_avx512.cpp, each compiled for its own
// instruction set and reached only from here.
#include "cemrl/nn/sgemm_blocked.h"

#include <stdexcept>
#include <string>

#include "cemrl/nn/packing_scratch.h"
#include "cemrl/nn/sgemm_blocking.h"

namespace cemrl::nn {

namespace sgemm {
float* blockScratch(int which, Index size) { return packingScratch<float>(which, size); }
}  // namespace sgemm

namespace {

using sgemm::KernelVariant;

// Whether the CPU and the OS run the variant's instructions. libgcc's answer covers the
// OS: it reports AVX2 and AVX-512 only where XGETBV says the YMM / ZMM state is saved.
bool cpuRuns(SgemmKernel kernel) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (kernel == SgemmKernel::Avx2) return avx2;
  if (kernel == SgemmKernel::Avx512) return avx2 && __builtin_cpu_supports("avx512f");
#endif
  (void)kernel;
  return false;
}

const KernelVariant* variantIfRuns(SgemmKernel kernel) {
  const KernelVariant* v = kernel == SgemmKernel::Avx512 ? sgemm::variant_avx512()
                           : kernel == SgemmKernel::Avx2 ? sgemm::variant_avx2()
                                                         : nullptr;
  return v != nullptr && cpuRuns(kernel) ? v : nullptr;
}

// The dispatch table's one entry: the widest variant this CPU runs, nullptr for none.
// Chosen at the first call (a function-local static: initialised once, thread-safe).
const KernelVariant* autoVariant() {
  static const KernelVariant* const chosen = [] {
    for (SgemmKernel kernel : {SgemmKernel::Avx512, SgemmKernel::Avx2})
      if (const KernelVariant* v = variantIfRuns(kernel)) return v;
    return static_cast<const KernelVariant*>(nullptr);
  }();
  return chosen;
}

const KernelVariant* variantOf(SgemmKernel kernel) {
  return kernel == SgemmKernel::Auto ? autoVariant() : variantIfRuns(kernel);
}

}  // namespace

const char* sgemmKernelName() {
  const KernelVariant* v = autoVariant();
  return v != nullptr ? v->name : nullptr;
}

bool haveSgemmKernel(SgemmKernel kernel) { return variantOf(kernel) != nullptr; }

bool sgemmKernelPays(Index m, Index n, Index, bool transpose_a, bool transpose_b) {
  const KernelVariant* v = autoVariant();
  if (v == nullptr) return false;
  const bool forward = !transpose_a && !transpose_b;
  if (m < (forward ? v->min_forward_rows : v->min_rows)) return false;
  if (!transpose_a && n < v->direct_below_cols) return n >= v->min_direct_cols;
  return n >= v->min_cols;
}

void sgemmBlocked(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
                  const float* b, Index ldb, bool transpose_b, float* c, Index ldc,
                  bool accumulate, SgemmKernel kernel) {
  const KernelVariant* v = variantOf(kernel);
  if (v == nullptr) {
    throw std::logic_error(
        std::string("sgemmBlocked: ") +
        (kernel == SgemmKernel::Avx512 ? "this build or CPU has no AVX-512F kernel"
         : kernel == SgemmKernel::Avx2 ? "this build or CPU has no AVX2 + FMA kernel"
                                       : "this CPU has no AVX2 with FMA (nor AVX-512)"));
  }
  v->product(m, n, k, a, lda, transpose_a, b, ldb, transpose_b, c, ldc, accumulate);
}

}  // namespace cemrl::nn
