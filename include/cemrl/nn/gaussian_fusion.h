#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Product of N Gaussian factors per row (paper Sec. 5.4): the encoder gives, for each
// of the N context transitions of a sample, a mean and a variance per (class, latent
// dim) row. Factors of sample b are the N consecutive columns b*N .. b*N+N-1, so the
// inputs are R x (N*B) and the fused outputs R x B:
//   W = sum_n 1/v_n,  var = 1/W,  mu = var * sum_n m_n / v_n.
// backward (sec. 9): dmu/dm_n = var/v_n, dmu/dv_n = (mu - m_n) var/v_n^2,
// dvar/dv_n = var^2/v_n^2.
template <typename Scalar>
class GaussianFusion {
 public:
  using Mat = Matrix<Scalar>;

  explicit GaussianFusion(Index num_factors);

  void forward(const ConstRef<Scalar>& means, const ConstRef<Scalar>& variances);
  void backward(const ConstRef<Scalar>& d_mean, const ConstRef<Scalar>& d_variance);

  Index numFactors() const { return n_; }
  const Mat& mean() const { return mu_; }
  const Mat& variance() const { return var_; }
  const Mat& factorMeanGrad() const { return d_means_; }
  const Mat& factorVarianceGrad() const { return d_vars_; }

 private:
  Index n_;
  Mat means_, inv_vars_;  // inputs kept for backward (1/v_n is used twice)
  Mat mu_, var_;
  Mat d_means_, d_vars_;
};

}  // namespace cemrl::nn
