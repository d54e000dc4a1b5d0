#include "cemrl/nn/linear.h"

#include <stdexcept>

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
void Linear<Scalar>::product(const ConstRef<Scalar>& x, Mat* relu_out) {
  requireShape("Linear", "input", x.rows(), x.cols(), inFeatures(), -1);
  y_.resize(outFeatures(), x.cols());
  gemm<Scalar>(y_, weight_, false, x, false, false);
  if (relu_out == nullptr) {
    y_.colwise() += bias_;
    return;
  }
  relu_out->resize(outFeatures(), x.cols());
  // A column at a time, so the ReLU reads what the bias wrote from L1.
  for (Index j = 0; j < y_.cols(); ++j) {
    y_.col(j) += bias_;
    relu_out->col(j) = y_.col(j).cwiseMax(Scalar(0));
  }
}

template <typename Scalar>
const typename Linear<Scalar>::Mat& Linear<Scalar>::forward(const ConstRef<Scalar>& x,
                                                            Mat* relu_out) {
  x_ = x;  // same size as before: Eigen copies without reallocating
  x_kept_ = true;
  product(x_, relu_out);
  return y_;
}

template <typename Scalar>
const typename Linear<Scalar>::Mat& Linear<Scalar>::forwardUncached(const ConstRef<Scalar>& x,
                                                                    Mat* relu_out) {
  // Without the copy, an input inside y_ or relu_out would be overwritten as it is read.
  auto overlaps = [&](const Mat* m) {
    return m != nullptr && m->size() > 0 && x.size() > 0 && x.data() < m->data() + m->size() &&
           m->data() < x.data() + x.outerStride() * x.cols();
  };
  if (overlaps(&y_) || overlaps(relu_out))
    throwShape("Linear", "forwardUncached: the input overlaps an output buffer");
  product(x, relu_out);
  x_kept_ = false;
  return y_;
}

template <typename Scalar>
const typename Linear<Scalar>::Mat& Linear<Scalar>::backward(const ConstRef<Scalar>& dy,
                                                             bool input_grad) {
  if (!x_kept_) {
    throw std::logic_error(
        "Linear::backward: the last forward kept no input (forwardUncached): use "
        "backwardWithInput");
  }
  return backwardWithInput(dy, x_, input_grad);
}

template <typename Scalar>
const typename Linear<Scalar>::Mat& Linear<Scalar>::backwardWithInput(const ConstRef<Scalar>& dy,
                                                                      const ConstRef<Scalar>& x,
                                                                      bool input_grad) {
  requireShape("Linear", "output gradient", dy.rows(), dy.cols(), outFeatures(), y_.cols());
  requireShape("Linear", "input", x.rows(), x.cols(), inFeatures(), y_.cols());
  gemm<Scalar>(weight_grad_, dy, false, x, true, true);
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
