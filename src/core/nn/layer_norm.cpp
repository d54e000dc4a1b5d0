#include "cemrl/nn/layer_norm.h"

#include <cmath>

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename LayerNorm<Scalar>::Mat& LayerNorm<Scalar>::forward(const ConstRef<Scalar>& x) {
  if (x.rows() < 1) throwShape("LayerNorm", "input has no features");
  const Index n = x.rows();
  y_.resize(n, x.cols());
  inv_std_.resize(x.cols());
  // Per column, so that no temporary is allocated; mean first, then the centred sum of
  // squares (no cancellation as in E[x^2] - E[x]^2).
  for (Index j = 0; j < x.cols(); ++j) {
    const auto col = x.col(j);
    const Scalar mean = col.sum() / Scalar(n);
    y_.col(j) = col.array() - mean;
    const Scalar var = y_.col(j).squaredNorm() / Scalar(n);
    inv_std_(j) = Scalar(1) / std::sqrt(var + Scalar(kEpsilon));
    y_.col(j) *= inv_std_(j);
  }
  return y_;
}

template <typename Scalar>
void LayerNorm<Scalar>::backwardInto(const ConstRef<Scalar>& dy, Mat& dx) const {
  requireSameShape("LayerNorm", "output gradient", dy, "output", y_);
  const Index n = y_.rows();
  dx.resize(n, dy.cols());
  // dx = inv_std * (dy - mean(dy) - y * mean(dy .* y)), per column.
  for (Index j = 0; j < dy.cols(); ++j) {
    const Scalar mean_dy = dy.col(j).sum() / Scalar(n);
    const Scalar mean_dy_y = dy.col(j).dot(y_.col(j)) / Scalar(n);
    dx.col(j) = inv_std_(j) * (dy.col(j).array() - mean_dy - y_.col(j).array() * mean_dy_y);
  }
}

template <typename Scalar>
const typename LayerNorm<Scalar>::Mat& LayerNorm<Scalar>::backward(const ConstRef<Scalar>& dy) {
  backwardInto(dy, dx_);
  return dx_;
}

template class LayerNorm<float>;
template class LayerNorm<double>;

}  // namespace cemrl::nn
