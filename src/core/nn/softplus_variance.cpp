#include "cemrl/nn/softplus_variance.h"

#include <string>

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
SoftplusVariance<Scalar>::SoftplusVariance(Scalar floor) : floor_(floor) {
  if (!(floor >= Scalar(0)))
    throw std::invalid_argument("SoftplusVariance: floor must be >= 0, got " +
                                std::to_string(floor));
}

template <typename Scalar>
const typename SoftplusVariance<Scalar>::Mat& SoftplusVariance<Scalar>::forward(
    const ConstRef<Scalar>& x) {
  const Mat& s = softplus_.forward(x);
  var_.resize(s.rows(), s.cols());
  var_ = s.array() + floor_;
  return var_;
}

template <typename Scalar>
const typename SoftplusVariance<Scalar>::Mat& SoftplusVariance<Scalar>::backward(
    const ConstRef<Scalar>& d_variance) {
  if (d_variance.rows() != var_.rows() || d_variance.cols() != var_.cols())
    requireSameShape("SoftplusVariance", "variance gradient", d_variance, "variance", var_);
  return softplus_.backward(d_variance);
}

template class SoftplusVariance<float>;
template class SoftplusVariance<double>;

}  // namespace cemrl::nn
