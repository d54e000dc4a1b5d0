#pragma once

#include "cemrl/eigen_core.h"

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
