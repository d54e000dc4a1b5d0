#pragma once

#include <random>

#include "cemrl/nn/param.h"
#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Fully connected layer y = W x + b on a batch (in x B -> out x B).
// forward keeps a copy of its input for backward; backward accumulates dW, db (call
// zeroGrad between steps) and returns dX. Buffers are reallocated only when the batch
// size changes, so a training loop at constant batch size does not allocate.
// forwardUncached keeps no copy, for a caller that holds the input until backward (an
// Mlp's hidden layers read the layer below's ReLU output): backwardWithInput is then
// given it. Either forward can write max(y, 0) too, in the same pass as the bias: an
// Mlp's hidden layer in one pass over y instead of three (bias, ReLU, the next layer's
// copy), the same bits.
template <typename Scalar>
class Linear {
 public:
  using Mat = Matrix<Scalar>;
  using Vec = Vector<Scalar>;

  // Zero weights and biases; initialise with the functions below (or Mlp does it).
  Linear(Index in_features, Index out_features);

  // relu_out, when given, is resized and set to max(y, 0).
  const Mat& forward(const ConstRef<Scalar>& x, Mat* relu_out = nullptr);
  const Mat& forwardUncached(const ConstRef<Scalar>& x, Mat* relu_out = nullptr);
  // With input_grad = false the dX product is skipped (first layer of a network whose
  // input needs no gradient) and the returned buffer is left as it was. backward needs
  // the input forward kept (std::logic_error after forwardUncached); backwardWithInput
  // takes the x of the last forward from the caller.
  const Mat& backward(const ConstRef<Scalar>& dy, bool input_grad = true);
  const Mat& backwardWithInput(const ConstRef<Scalar>& dy, const ConstRef<Scalar>& x,
                               bool input_grad = true);
  void zeroGrad();

  // Weights uniform in [-bound, bound); biases uniform or constant.
  void initWeightsUniform(std::mt19937_64& rng, Scalar bound);
  void initBiasUniform(std::mt19937_64& rng, Scalar bound);
  void initBiasConstant(Scalar value);

  // W (out x in) then b (out x 1).
  ParamList<Scalar> params();

  Index inFeatures() const { return weight_.cols(); }
  Index outFeatures() const { return weight_.rows(); }
  Mat& weight() { return weight_; }
  const Mat& weight() const { return weight_; }
  Vec& bias() { return bias_; }
  const Vec& bias() const { return bias_; }
  const Mat& weightGrad() const { return weight_grad_; }
  const Vec& biasGrad() const { return bias_grad_; }
  Mat& weightGrad() { return weight_grad_; }
  Vec& biasGrad() { return bias_grad_; }
  const Mat& output() const { return y_; }
  const Mat& inputGrad() const { return dx_; }

 private:
  Mat weight_, weight_grad_;
  Vec bias_, bias_grad_;
  // y = W x + b (and relu_out) for forward and forwardUncached.
  void product(const ConstRef<Scalar>& x, Mat* relu_out);

  Mat x_, y_, dx_;
  bool x_kept_ = false;  // x_ is the last forward's input
};

}  // namespace cemrl::nn
