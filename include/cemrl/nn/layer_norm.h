#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Layer normalisation without a learned gain or bias (Ba et al. 2016; PyTorch's
// LayerNorm with elementwise_affine=False): each column (one sample) of an n x B batch
// becomes (x - mean) / sqrt(var + eps), with the biased variance over its n features.
// No parameters, so a network that uses it keeps its parameter list, its checkpoint
// tensors and its Polyak update; the Linear that follows supplies scale and shift.
// Buffers are reused at constant batch size.
template <typename Scalar>
class LayerNorm {
 public:
  using Mat = Matrix<Scalar>;

  static constexpr double kEpsilon = 1e-5;  // as PyTorch's default

  const Mat& forward(const ConstRef<Scalar>& x);
  const Mat& backward(const ConstRef<Scalar>& dy);
  // backward's product into a caller's buffer, for callers that must leave this
  // layer's buffers alone (a const network read by another thread).
  void backwardInto(const ConstRef<Scalar>& dy, Mat& dx) const;
  const Mat& output() const { return y_; }

 private:
  Mat y_, dx_;
  RowVector<Scalar> inv_std_;  // 1 / sqrt(var + eps) per column
};

}  // namespace cemrl::nn
