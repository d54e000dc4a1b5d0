#include "cemrl/nn/linear.h"

#include "cemrl/nn/gemm.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
Linear<Scalar>::Linear(Index in_features, Index out_features)
    : weight_(Mat::Zero(out_features, in_features)),
      weight_grad_(Mat::Zero(out_features, in_features)),
      bias_(Vec::Zero(out_features)),
      bias_grad_(Vec::Zero(out_features)) {
  if (in_features <= 0 || out_features <= 0)
    throwShape("Linear", "sizes must be positive, got " + shapeString(in_features, out_features));
}

template <typename Scalar>
const typename Linear<Scalar>::Mat& Linear<Scalar>::forward(const ConstRef<Scalar>& x) {
  requireShape("Linear", "input", x.rows(), x.cols(), inFeatures(), -1);
  x_ = x;  // same size as before: Eigen copies without reallocating
  y_.resize(outFeatures(), x.cols());
  gemm<Scalar>(y_, weight_, false, x_, false, false);
  y_.colwise() += bias_;
  return y_;
}

template <typename Scalar>
const typename Linear<Scalar>::Mat& Linear<Scalar>::backward(const ConstRef<Scalar>& dy,
                                                             bool input_grad) {
  requireShape("Linear", "output gradient", dy.rows(), dy.cols(), outFeatures(), x_.cols());
  gemm<Scalar>(weight_grad_, dy, false, x_, true, true);
  bias_grad_ += dy.rowwise().sum();
  if (input_grad) {
    dx_.resize(inFeatures(), dy.cols());
    gemm<Scalar>(dx_, weight_, true, dy, false, false);
  }
  return dx_;
}

template <typename Scalar>
void Linear<Scalar>::zeroGrad() {
  weight_grad_.setZero();
  bias_grad_.setZero();
}

template <typename Scalar>
void Linear<Scalar>::initWeightsUniform(std::mt19937_64& rng, Scalar bound) {
  fillUniform(weight_, rng, -bound, bound);
}

template <typename Scalar>
void Linear<Scalar>::initBiasUniform(std::mt19937_64& rng, Scalar bound) {
  fillUniform(bias_, rng, -bound, bound);
}

template <typename Scalar>
void Linear<Scalar>::initBiasConstant(Scalar value) {
  bias_.setConstant(value);
}

template <typename Scalar>
ParamList<Scalar> Linear<Scalar>::params() {
  return {{weight_.data(), weight_grad_.data(), weight_.rows(), weight_.cols()},
          {bias_.data(), bias_grad_.data(), bias_.rows(), 1}};
}

template class Linear<float>;
template class Linear<double>;

}  // namespace cemrl::nn
