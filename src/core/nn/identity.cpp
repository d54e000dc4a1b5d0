#include "cemrl/nn/identity.h"

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename Identity<Scalar>::Mat& Identity<Scalar>::forward(const ConstRef<Scalar>& x) {
  y_ = x;
  return y_;
}

template <typename Scalar>
const typename Identity<Scalar>::Mat& Identity<Scalar>::backward(const ConstRef<Scalar>& dy) {
  requireSameShape("Identity", "output gradient", dy, "output", y_);
  dx_ = dy;
  return dx_;
}

template class Identity<float>;
template class Identity<double>;

}  // namespace cemrl::nn
