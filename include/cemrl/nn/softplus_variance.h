#pragma once

#include "cemrl/nn/softplus.h"
#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Variance head var = softplus(x) + floor (encoder, paper Sec. 5.4). The floor keeps
// 1/var finite in the product-of-Gaussians fusion; dvar/dx = sigmoid(x).
template <typename Scalar>
class SoftplusVariance {
 public:
  using Mat = Matrix<Scalar>;

  static constexpr double kDefaultFloor = 1e-7;

  explicit SoftplusVariance(Scalar floor = Scalar(kDefaultFloor));

  const Mat& forward(const ConstRef<Scalar>& x);
  const Mat& backward(const ConstRef<Scalar>& d_variance);

  Scalar floor() const { return floor_; }
  const Mat& output() const { return var_; }

 private:
  Scalar floor_;
  Softplus<Scalar> softplus_;
  Mat var_;
};

}  // namespace cemrl::nn
