#pragma once

// GCC 12 reports -W(maybe-)uninitialized inside its own AVX-512 intrinsic headers when
// Eigen's packet code is inlined with -march=native (the `__m256d __Y = __Y;` idiom of
// _mm256_undefined_pd, a known false positive). The warning is attributed to the
// intrinsic header's lines, so silencing it while those headers are first read hides
// only that case.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wunused-variable"  // Eigen 3.4 AVX PacketMath.h, with -I instead of -isystem
#endif
#include <Eigen/Core>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace cemrl::nn {

// Batches are matrices with one sample per column (Eigen is column-major, so a sample
// is contiguous and a batch of B samples of width n is n x B).
template <typename Scalar>
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
template <typename Scalar>
using RowVector = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;

// Inputs are taken as Ref so that blocks of a bigger matrix (e.g. the [s, a, z] parts
// of a batch) can be passed without a copy.
template <typename Scalar>
using ConstRef = Eigen::Ref<const Matrix<Scalar>>;

using Index = Eigen::Index;

}  // namespace cemrl::nn
