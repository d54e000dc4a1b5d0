#include "cemrl/nn/gaussian_kl.h"

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename GaussianKl<Scalar>::Mat& GaussianKl<Scalar>::forward(
    const ConstRef<Scalar>& mean, const ConstRef<Scalar>& variance,
    const ConstRef<Scalar>& prior_mean, const ConstRef<Scalar>& prior_std) {
  requireSameShape("GaussianKl", "mean", mean, "variance", variance);
  requireSameShape("GaussianKl", "prior mean", prior_mean, "prior std", prior_std);
  const Index r = mean.rows(), b = mean.cols();
  broadcast_ = prior_mean.cols() == 1 && b != 1;
  if (!broadcast_) requireSameShape("GaussianKl", "prior mean", prior_mean, "mean", mean);
  else requireShape("GaussianKl", "prior mean", prior_mean.rows(), prior_mean.cols(), r, 1);
  s_.resize(r, b);
  if (broadcast_) s_.colwise() = prior_std.col(0);
  else s_ = prior_std;
  diff_.resize(r, b);
  if (broadcast_) diff_ = mean.colwise() - prior_mean.col(0);
  else diff_ = mean - prior_mean;
  var_ = variance;
  inv_s2_.resize(r, b);
  inv_s2_ = s_.array().square().inverse();
  kl_.resize(r, b);
  // log(var/s^2) as log var - 2 log s: no overflow of the ratio.
  kl_ = Scalar(0.5) * ((var_.array() + diff_.array().square()) * inv_s2_.array() - Scalar(1) -
                       var_.array().log() + Scalar(2) * s_.array().log());
  return kl_;
}

template <typename Scalar>
void GaussianKl<Scalar>::backward(const ConstRef<Scalar>& d_kl) {
  requireSameShape("GaussianKl", "KL gradient", d_kl, "KL", kl_);
  const Index r = kl_.rows(), b = kl_.cols();
  d_mean_.resize(r, b);
  d_mean_ = d_kl.array() * diff_.array() * inv_s2_.array();
  d_var_.resize(r, b);
  d_var_ = Scalar(0.5) * d_kl.array() * (inv_s2_.array() - var_.array().inverse());
  // dKL/dp = -dKL/dmu; dKL/ds = (1 - (var + (mu - p)^2)/s^2) / s.
  d_std_full_.resize(r, b);
  d_std_full_ = d_kl.array() *
                (Scalar(1) - (var_.array() + diff_.array().square()) * inv_s2_.array()) /
                s_.array();
  if (broadcast_) {
    d_prior_mean_.resize(r, 1);
    d_prior_mean_ = -d_mean_.rowwise().sum();
    d_prior_std_.resize(r, 1);
    d_prior_std_ = d_std_full_.rowwise().sum();
  } else {
    d_prior_mean_.resize(r, b);
    d_prior_mean_ = -d_mean_;
    d_prior_std_ = d_std_full_;
  }
}

template class GaussianKl<float>;
template class GaussianKl<double>;

}  // namespace cemrl::nn
