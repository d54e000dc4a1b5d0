#include "cemrl/nn/categorical_kl.h"

#include <cmath>
#include <limits>

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename CategoricalKl<Scalar>::Row& CategoricalKl<Scalar>::forward(
    const ConstRef<Scalar>& q) {
  if (q.rows() == 0) throwShape("CategoricalKl", "q has no classes (" + shapeString(q.rows(), q.cols()) + ")");
  log_q_.resize(q.rows(), q.cols());
  log_q_ = q.array().max(std::numeric_limits<Scalar>::min()).log();
  kl_.resize(q.cols());
  kl_ = (q.array() * log_q_.array()).colwise().sum();
  kl_.array() += Scalar(std::log(static_cast<double>(q.rows())));
  return kl_;
}

template <typename Scalar>
const typename CategoricalKl<Scalar>::Mat& CategoricalKl<Scalar>::backward(
    const Eigen::Ref<const Row>& d_kl) {
  requireShape("CategoricalKl", "KL gradient", d_kl.rows(), d_kl.cols(), 1, kl_.cols());
  d_q_.resize(log_q_.rows(), log_q_.cols());
  d_q_ = (log_q_.array() + Scalar(1)).rowwise() * d_kl.array();
  return d_q_;
}

template class CategoricalKl<float>;
template class CategoricalKl<double>;

}  // namespace cemrl::nn
