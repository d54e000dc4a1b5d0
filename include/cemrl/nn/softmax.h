#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Softmax over each column (one distribution per sample), shifted by the column
// maximum so exp never overflows. backward is the Jacobian-vector product
// dx = y * (dy - <dy, y>), per column.
template <typename Scalar>
class Softmax {
 public:
  using Mat = Matrix<Scalar>;

  const Mat& forward(const ConstRef<Scalar>& x);
  const Mat& backward(const ConstRef<Scalar>& dy);
  const Mat& output() const { return y_; }

 private:
  Mat y_, dx_;
};

}  // namespace cemrl::nn
