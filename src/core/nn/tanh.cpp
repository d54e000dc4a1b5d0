#include "cemrl/nn/tanh.h"

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename Tanh<Scalar>::Mat& Tanh<Scalar>::forward(const ConstRef<Scalar>& x) {
  y_.resize(x.rows(), x.cols());
  y_ = x.array().tanh();
  return y_;
}

template <typename Scalar>
const typename Tanh<Scalar>::Mat& Tanh<Scalar>::backward(const ConstRef<Scalar>& dy) {
  requireSameShape("Tanh", "output gradient", dy, "output", y_);
  dx_.resize(dy.rows(), dy.cols());
  dx_ = dy.array() * (Scalar(1) - y_.array().square());
  return dx_;
}

template class Tanh<float>;
template class Tanh<double>;

}  // namespace cemrl::nn
