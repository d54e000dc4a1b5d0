#include "cemrl/nn/softplus.h"

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename Softplus<Scalar>::Mat& Softplus<Scalar>::forward(const ConstRef<Scalar>& x) {
  x_ = x;
  e_.resize(x.rows(), x.cols());
  e_ = (-x_.array().abs()).exp();
  y_.resize(x.rows(), x.cols());
  y_ = x_.array().max(Scalar(0)) + e_.array().log1p();
  return y_;
}

template <typename Scalar>
const typename Softplus<Scalar>::Mat& Softplus<Scalar>::backward(const ConstRef<Scalar>& dy) {
  requireSameShape("Softplus", "output gradient", dy, "output", y_);
  dx_.resize(dy.rows(), dy.cols());
  // sigmoid(x) = 1 / (1 + e) for x >= 0 and e / (1 + e) for x < 0, with e = exp(-|x|).
  dx_ = dy.array() * (x_.array() >= Scalar(0)).select(Scalar(1), e_.array()) /
        (Scalar(1) + e_.array());
  return dx_;
}

template class Softplus<float>;
template class Softplus<double>;

}  // namespace cemrl::nn
