#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Squared error 0.5 * ||yhat - y||^2 per sample (summed over rows).
// forward: the batch mean, backward: its gradient (yhat - y) / B.
// The per-sample variants serve weighted sums such as the ELBO's
// sum_k q(y=k|c) L_dec^(k): backwardPerSample scales column b by weight(b).
template <typename Scalar>
class MseLoss {
 public:
  using Mat = Matrix<Scalar>;
  using Row = RowVector<Scalar>;

  Scalar forward(const ConstRef<Scalar>& prediction, const ConstRef<Scalar>& target);
  // Gradient of the mean w.r.t. the prediction, times scale.
  const Mat& backward(Scalar scale = Scalar(1));

  // 1 x B losses; backwardPerSample(w) returns (yhat - y) * w(b) per column.
  const Row& forwardPerSample(const ConstRef<Scalar>& prediction, const ConstRef<Scalar>& target);
  const Mat& backwardPerSample(const Eigen::Ref<const Row>& weight);

 private:
  Mat diff_, grad_;
  Row per_sample_;
};

}  // namespace cemrl::nn
