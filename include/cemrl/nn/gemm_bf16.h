#pragma once

// Matrix products with bf16 operands and fp32 accumulation (mixed-precision training:
// fp32 master weights and activations, each operand rounded to bf16 as it is packed,
// products summed in fp32, an fp32 result). On CPUs with AVX512-BF16 (vdpbf16ps: two
// bf16 products per fp32 lane, twice the multiply-adds of an fp32 FMA) the hardware
// kernel runs, chosen at run time so that the rest of the build needs no -m flags;
// elsewhere a portable emulation runs with the same operand rounding.
//
// Bit-identity of the two (checked on Zen 5 in test_gemm_bf16): the emulation performs
// the arithmetic that vdpbf16ps performs, in its order, so hardware and emulation give
// the same bits for every finite result (NaN results are NaN in both; their payloads
// are not specified). What it reproduces:
//  - operands: VCVTNE2PS2BF16's rounding: round to nearest even, fp32 denormals to a
//    zero of their sign, NaN kept NaN with its quiet bit set, overflow to inf;
//  - each fp32 lane takes a pair of depths (2q, 2q+1) per instruction, as two FMAs in
//    this order: acc = fma(a[2q+1], b[2q+1], acc), then acc = fma(a[2q], b[2q], acc),
//    each rounded to nearest even with denormal inputs as zero and a tiny result
//    flushed to a zero of its sign, tininess as x86 detects it (after rounding to 24
//    bits with an unbounded exponent: 2^-126 - 2^-150 flushes though it rounds to
//    FLT_MIN), MXCSR ignored (Intel SDM's pseudo-code; Zen 5 agreed on 3.2M random and
//    3.2M denormal/inf/NaN-heavy lanes and on that edge; other orders or one rounding of
//    the pair did not); an odd depth is padded with bf16 +0;
//  - the depth is summed in blocks of kBf16DepthBlock from +0, each block's sum added
//    to C in order with a plain fp32 add (under the caller's MXCSR in both kernels), as
//    the blocked kernel does.
// Speed of the emulation (Zen 5, Release build, the SAC update's products): about 110
// GFLOP/s built for AVX-512 and 75 for AVX2 (its FMAs flush through MXCSR's
// flush-to-zero), against 380 for the hardware kernel and 195 / 109 for our fp32 ones;
// builds without FMA flush in software and call libm's fmaf: the same bits, far slower.

#include <cstdint>
#include <optional>
#include <string_view>

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Which arithmetic nn::gemm<float> uses on the calling thread (gemm<double> ignores it).
// Thread-local because a product runs on the thread that calls it: a trainer sets it on
// every thread that runs its updates (TaskPair's worker included) and leaves inference
// and gradient checks at the Fp32 default.
enum class Precision { Fp32, Bf16 };

Precision gemmPrecision();
void setGemmPrecision(Precision precision);

// Sets this thread's precision for a scope and restores the previous one.
class ScopedGemmPrecision {
 public:
  explicit ScopedGemmPrecision(Precision precision) : previous_(gemmPrecision()) {
    setGemmPrecision(precision);
  }
  ~ScopedGemmPrecision() { setGemmPrecision(previous_); }
  ScopedGemmPrecision(const ScopedGemmPrecision&) = delete;
  ScopedGemmPrecision& operator=(const ScopedGemmPrecision&) = delete;

 private:
  Precision previous_;
};

// "fp32" / "bf16" (the names a config key would take); nullopt for any other name.
const char* precisionName(Precision precision);
std::optional<Precision> precisionFromName(std::string_view name);

// fp32 -> bf16 bits as VCVTNE2PS2BF16 converts (see above), and back (exact).
std::uint16_t bf16FromFloat(float x);
float floatFromBf16(std::uint16_t bits);
inline float roundToBf16(float x) { return floatFromBf16(bf16FromFloat(x)); }

// Depth of the blocks that the kernels sum from zero (even, so that pairs never straddle
// a block).
constexpr Index kBf16DepthBlock = 256;

// Whether this CPU (and OS) runs AVX512-BF16.
bool haveBf16Hardware();

enum class Bf16Kernel {
  Auto,      // the hardware kernel where the CPU has it, else the emulation
  Hardware,  // throws std::logic_error where the CPU lacks AVX512-BF16
  Emulated,
};
// The kernel that Auto picks here: "avx512bf16" or "emulated".
const char* bf16KernelName();

// C (+)= op(A) * op(B) with the operands rounded to bf16, as sgemmBlocked takes them
// (column-major; C m x n, op(A) m x k, op(B) k x n; op(X) = X^T where asked, X then
// stored k x m, n x k); C is only written when accumulate is false. Any shape (k odd,
// one row or column included). A column's bits depend only on its own column of op(B),
// never on n or the column's position (nn::gemmColumnsAsIn relies on it). Packing
// buffers are kept per thread and grown only for a larger product.
void gemmBf16(Index m, Index n, Index k, const float* a, Index lda, bool transpose_a,
              const float* b, Index ldb, bool transpose_b, float* c, Index ldc, bool accumulate,
              Bf16Kernel kernel = Bf16Kernel::Auto);

}  // namespace cemrl::nn
