#include "cemrl/nn/softmax.h"

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename Softmax<Scalar>::Mat& Softmax<Scalar>::forward(const ConstRef<Scalar>& x) {
  if (x.rows() == 0) throwShape("Softmax", "input has no rows (" + shapeString(x.rows(), x.cols()) + ")");
  y_.resize(x.rows(), x.cols());
  for (Index j = 0; j < x.cols(); ++j) {
    const Scalar m = x.col(j).maxCoeff();
    y_.col(j) = (x.col(j).array() - m).exp();
    y_.col(j) /= y_.col(j).sum();
  }
  return y_;
}

template <typename Scalar>
const typename Softmax<Scalar>::Mat& Softmax<Scalar>::backward(const ConstRef<Scalar>& dy) {
  requireSameShape("Softmax", "output gradient", dy, "output", y_);
  dx_.resize(dy.rows(), dy.cols());
  for (Index j = 0; j < dy.cols(); ++j) {
    const Scalar s = dy.col(j).dot(y_.col(j));
    dx_.col(j) = y_.col(j).array() * (dy.col(j).array() - s);
  }
  return dx_;
}

template class Softmax<float>;
template class Softmax<double>;

}  // namespace cemrl::nn
