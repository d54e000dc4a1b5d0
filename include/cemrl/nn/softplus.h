#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// y = log(1 + exp(x)), computed as max(x, 0) + log1p(exp(-|x|)) so it neither
// overflows for large x nor loses precision for very negative x. dy/dx = sigmoid(x).
// Elementwise on an n x B batch; buffers are reused at constant batch size.
template <typename Scalar>
class Softplus {
 public:
  using Mat = Matrix<Scalar>;

  const Mat& forward(const ConstRef<Scalar>& x);
  const Mat& backward(const ConstRef<Scalar>& dy);
  const Mat& output() const { return y_; }

 private:
  Mat y_, dx_;
  Mat x_;
  Mat e_;  // exp(-|x|), shared by the value and the sigmoid in backward
};

}  // namespace cemrl::nn
