#include "cemrl/nn/gaussian_fusion.h"

#include <string>

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
GaussianFusion<Scalar>::GaussianFusion(Index num_factors) : n_(num_factors) {
  if (num_factors <= 0)
    throw std::invalid_argument("GaussianFusion: number of factors must be positive, got " +
                                std::to_string(num_factors));
}

template <typename Scalar>
void GaussianFusion<Scalar>::forward(const ConstRef<Scalar>& means,
                                     const ConstRef<Scalar>& variances) {
  requireSameShape("GaussianFusion", "means", means, "variances", variances);
  if (means.cols() % n_ != 0)
    throwShape("GaussianFusion", "input is " + shapeString(means.rows(), means.cols()) +
                                     ", columns must be a multiple of " + std::to_string(n_) +
                                     " factors");
  const Index r = means.rows(), b = means.cols() / n_;
  means_ = means;
  inv_vars_.resize(r, means.cols());
  inv_vars_ = variances.array().inverse();
  mu_.resize(r, b);
  var_.resize(r, b);
  for (Index j = 0; j < b; ++j) {
    auto inv = inv_vars_.middleCols(j * n_, n_);
    var_.col(j) = inv.rowwise().sum().cwiseInverse();
    mu_.col(j) = var_.col(j).cwiseProduct(
        means_.middleCols(j * n_, n_).cwiseProduct(inv).rowwise().sum());
  }
}

template <typename Scalar>
void GaussianFusion<Scalar>::backward(const ConstRef<Scalar>& d_mean,
                                      const ConstRef<Scalar>& d_variance) {
  requireSameShape("GaussianFusion", "mean gradient", d_mean, "mean", mu_);
  requireSameShape("GaussianFusion", "variance gradient", d_variance, "variance", var_);
  d_means_.resize(means_.rows(), means_.cols());
  d_vars_.resize(means_.rows(), means_.cols());
  for (Index j = 0; j < mu_.cols(); ++j) {
    for (Index n = 0; n < n_; ++n) {
      const Index c = j * n_ + n;
      // w = var / v_n, the factor's share of the fused precision.
      const auto w = var_.col(j).array() * inv_vars_.col(c).array();
      d_means_.col(c) = d_mean.col(j).array() * w;
      d_vars_.col(c) = (d_mean.col(j).array() * (mu_.col(j) - means_.col(c)).array() +
                        d_variance.col(j).array() * var_.col(j).array()) *
                       w * inv_vars_.col(c).array();
    }
  }
}

template class GaussianFusion<float>;
template class GaussianFusion<double>;

}  // namespace cemrl::nn
