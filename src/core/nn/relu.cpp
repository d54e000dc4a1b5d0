#include "cemrl/nn/relu.h"

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename ReLU<Scalar>::Mat& ReLU<Scalar>::forward(const ConstRef<Scalar>& x) {
  y_.resize(x.rows(), x.cols());
  y_ = x.cwiseMax(Scalar(0));
  return y_;
}

template <typename Scalar>
const typename ReLU<Scalar>::Mat& ReLU<Scalar>::backward(const ConstRef<Scalar>& dy) {
  requireSameShape("ReLU", "output gradient", dy, "output", y_);
  dx_.resize(dy.rows(), dy.cols());
  dx_ = (y_.array() > Scalar(0)).select(dy.array(), Scalar(0));
  return dx_;
}

template class ReLU<float>;
template class ReLU<double>;

}  // namespace cemrl::nn
