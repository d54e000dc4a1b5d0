#include "cemrl/nn/gaussian_sample.h"

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename GaussianSample<Scalar>::Mat& GaussianSample<Scalar>::forward(
    const ConstRef<Scalar>& mean, const ConstRef<Scalar>& variance, const ConstRef<Scalar>& eps) {
  requireSameShape("GaussianSample", "mean", mean, "variance", variance);
  requireSameShape("GaussianSample", "mean", mean, "eps", eps);
  z_.resize(mean.rows(), mean.cols());
  z_ = mean.array() + variance.array().sqrt() * eps.array();
  eps_over_2std_.resize(mean.rows(), mean.cols());
  eps_over_2std_ = Scalar(0.5) * eps.array() * variance.array().rsqrt();
  return z_;
}

template <typename Scalar>
void GaussianSample<Scalar>::backward(const ConstRef<Scalar>& d_z) {
  requireSameShape("GaussianSample", "sample gradient", d_z, "sample", z_);
  d_mean_ = d_z;
  d_var_.resize(d_z.rows(), d_z.cols());
  d_var_ = d_z.array() * eps_over_2std_.array();
}

template class GaussianSample<float>;
template class GaussianSample<double>;

}  // namespace cemrl::nn
