#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Reparameterised draw z = mu + sqrt(var) * eps with eps ~ N(0, 1) given by the
// caller (so the draw is reproducible and testable). dz/dmu = 1,
// dz/dvar = eps / (2 sqrt(var)). Note: the released code used var as the scale; we use
// the standard deviation sqrt(var) (paper Sec. 5.4).
template <typename Scalar>
class GaussianSample {
 public:
  using Mat = Matrix<Scalar>;

  const Mat& forward(const ConstRef<Scalar>& mean, const ConstRef<Scalar>& variance,
                     const ConstRef<Scalar>& eps);
  void backward(const ConstRef<Scalar>& d_z);

  const Mat& sample() const { return z_; }
  const Mat& meanGrad() const { return d_mean_; }
  const Mat& varianceGrad() const { return d_var_; }

 private:
  Mat eps_over_2std_;  // eps / (2 sqrt(var)), all backward needs besides dz
  Mat z_, d_mean_, d_var_;
};

}  // namespace cemrl::nn
