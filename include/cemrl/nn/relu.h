#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// y = max(x, 0). The derivative at 0 is taken as 0.
// Elementwise on an n x B batch; buffers are reused at constant batch size.
template <typename Scalar>
class ReLU {
 public:
  using Mat = Matrix<Scalar>;

  const Mat& forward(const ConstRef<Scalar>& x);
  const Mat& backward(const ConstRef<Scalar>& dy);
  const Mat& output() const { return y_; }

 private:
  Mat y_, dx_;  // y > 0 is the mask for backward
};

}  // namespace cemrl::nn
