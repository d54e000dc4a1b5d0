#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// y = x. Lets a head without an output nonlinearity use the same interface; it copies
// the input into its own buffer so the returned reference does not alias the caller's.
// Elementwise on an n x B batch; buffers are reused at constant batch size.
template <typename Scalar>
class Identity {
 public:
  using Mat = Matrix<Scalar>;

  const Mat& forward(const ConstRef<Scalar>& x);
  const Mat& backward(const ConstRef<Scalar>& dy);
  const Mat& output() const { return y_; }

 private:
  Mat y_, dx_;
};

}  // namespace cemrl::nn
