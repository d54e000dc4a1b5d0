#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// y = tanh(x); backward uses 1 - y^2 from the stored output.
// Elementwise on an n x B batch; buffers are reused at constant batch size.
template <typename Scalar>
class Tanh {
 public:
  using Mat = Matrix<Scalar>;

  const Mat& forward(const ConstRef<Scalar>& x);
  const Mat& backward(const ConstRef<Scalar>& dy);
  const Mat& output() const { return y_; }

 private:
  Mat y_, dx_;
};

}  // namespace cemrl::nn
