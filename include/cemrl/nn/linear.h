#pragma once

#include <random>

#include "cemrl/nn/param.h"
#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Fully connected layer y = W x + b on a batch (in x B -> out x B).
// forward keeps a copy of its input for backward; backward accumulates dW, db (call
// zeroGrad between steps) and returns dX. Buffers are reallocated only when the batch
// size changes, so a training loop at constant batch size does not allocate.
template <typename Scalar>
class Linear {
 public:
  using Mat = Matrix<Scalar>;
  using Vec = Vector<Scalar>;

  // Zero weights and biases; initialise with the functions below (or Mlp does it).
  Linear(Index in_features, Index out_features);

  const Mat& forward(const ConstRef<Scalar>& x);
  // With input_grad = false the dX product is skipped (first layer of a network whose
  // input needs no gradient) and the returned buffer is left as it was.
  const Mat& backward(const ConstRef<Scalar>& dy, bool input_grad = true);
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
  Mat x_, y_, dx_;
};

}  // namespace cemrl::nn
