#include "cemrl/nn/tanh_gaussian.h"

#include <cmath>

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename TanhGaussian<Scalar>::Mat& TanhGaussian<Scalar>::forward(
    const ConstRef<Scalar>& mean, const ConstRef<Scalar>& log_std, const ConstRef<Scalar>& eps) {
  requireSameShape("TanhGaussian", "mean", mean, "log_std", log_std);
  requireSameShape("TanhGaussian", "mean", mean, "eps", eps);
  const Index a = mean.rows(), b = mean.cols();
  const Scalar lo = Scalar(kLogStdMin), hi = Scalar(kLogStdMax);
  eps_ = eps;
  in_range_.resize(a, b);
  in_range_ = (log_std.array() >= lo && log_std.array() <= hi).template cast<Scalar>();
  sigma_.resize(a, b);
  sigma_ = log_std.array().max(lo).min(hi).exp();
  u_.resize(a, b);
  u_ = mean.array() + sigma_.array() * eps_.array();
  action_.resize(a, b);
  action_ = u_.array().tanh();
  // Per-dimension terms of log pi; softplus(-2u) = max(-2u, 0) + log1p(exp(-|2u|)).
  const Scalar half_log_2pi = Scalar(0.5 * std::log(2.0 * M_PI));
  const Scalar log2 = Scalar(std::log(2.0));
  terms_.resize(a, b);
  terms_ = Scalar(-0.5) * eps_.array().square() - log_std.array().max(lo).min(hi) - half_log_2pi -
           Scalar(2) * (log2 - u_.array() - (Scalar(-2) * u_.array()).max(Scalar(0)) -
                        (Scalar(-2) * u_.array().abs()).exp().log1p());
  log_prob_.resize(b);
  log_prob_ = terms_.colwise().sum();
  return action_;
}

template <typename Scalar>
void TanhGaussian<Scalar>::backward(const ConstRef<Scalar>& d_action,
                                    const Eigen::Ref<const Row>& d_log_prob) {
  requireSameShape("TanhGaussian", "action gradient", d_action, "action", action_);
  requireShape("TanhGaussian", "log-prob gradient", d_log_prob.rows(), d_log_prob.cols(), 1,
               action_.cols());
  const Index a = action_.rows(), b = action_.cols();
  // dlogpi/du = -d log(1 - tanh(u)^2)/du = 2 tanh(u); da/du = 1 - a^2.
  d_u_.resize(a, b);
  d_u_ = (Scalar(2) * action_.array()).rowwise() * d_log_prob.array();
  d_u_.array() += d_action.array() * (Scalar(1) - action_.array().square());
  d_mean_ = d_u_;
  // du/dlog_std = sigma * eps, and the -log sigma term gives -dL/dlogpi.
  d_log_std_.resize(a, b);
  d_log_std_ = (d_u_.array() * sigma_.array() * eps_.array()).rowwise() - d_log_prob.array();
  d_log_std_.array() *= in_range_.array();
}

template <typename Scalar>
const typename TanhGaussian<Scalar>::Mat& TanhGaussian<Scalar>::deterministic(
    const ConstRef<Scalar>& mean) {
  mode_.resize(mean.rows(), mean.cols());
  mode_ = mean.array().tanh();
  return mode_;
}

template class TanhGaussian<float>;
template class TanhGaussian<double>;

}  // namespace cemrl::nn
