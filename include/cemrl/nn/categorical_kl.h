#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// KL(Cat(q) || Uniform(K)) = sum_k q_k log q_k + log K per column of a K x B matrix of
// class probabilities; dKL/dq_k = log q_k + 1. q_k = 0 contributes 0 to the value
// (the limit of q log q) and log q is taken of max(q, smallest normal) so the gradient
// stays finite.
template <typename Scalar>
class CategoricalKl {
 public:
  using Mat = Matrix<Scalar>;
  using Row = RowVector<Scalar>;

  const Row& forward(const ConstRef<Scalar>& q);
  const Mat& backward(const Eigen::Ref<const Row>& d_kl);

  const Row& kl() const { return kl_; }
  const Mat& probabilityGrad() const { return d_q_; }

 private:
  Mat log_q_;  // guarded log q
  Row kl_;
  Mat d_q_;
};

}  // namespace cemrl::nn
