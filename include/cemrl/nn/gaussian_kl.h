#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// KL(N(mu, var) || N(p, s^2)) per element (one latent dim of one class of one sample):
//   0.5 * (var/s^2 + (mu - p)^2/s^2 - 1 - log(var/s^2)).
// mu, var are R x B. The prior mean p and std s are R x B, or R x 1 for a prior shared
// by the whole batch (the learned prior p(z|k) depends on the class only); in that case
// their gradients are summed over the batch and come back R x 1.
// backward takes dL/dKL per element, so callers can weight by q(y=k|c) and alpha_KL.
template <typename Scalar>
class GaussianKl {
 public:
  using Mat = Matrix<Scalar>;

  const Mat& forward(const ConstRef<Scalar>& mean, const ConstRef<Scalar>& variance,
                     const ConstRef<Scalar>& prior_mean, const ConstRef<Scalar>& prior_std);
  void backward(const ConstRef<Scalar>& d_kl);

  const Mat& kl() const { return kl_; }
  const Mat& meanGrad() const { return d_mean_; }
  const Mat& varianceGrad() const { return d_var_; }
  const Mat& priorMeanGrad() const { return d_prior_mean_; }
  const Mat& priorStdGrad() const { return d_prior_std_; }

 private:
  bool broadcast_ = false;
  Mat diff_, var_, inv_s2_, s_;  // mu - p, var, 1/s^2 and s, expanded to R x B
  Mat kl_;
  Mat d_mean_, d_var_, d_prior_mean_, d_prior_std_;
  Mat d_std_full_;  // per element, before the batch sum of the broadcast case
};

}  // namespace cemrl::nn
