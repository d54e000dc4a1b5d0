#pragma once

#include <random>
#include <vector>

#include "cemrl/nn/linear.h"
#include "cemrl/nn/param.h"
#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Multilayer perceptron: widths {in, h1, ..., hk, out} give Linear layers with ReLU
// between them and a linear output (add an output activation layer outside).
// Initialised as in rlkit's Mlp: hidden weights U(-1/sqrt(fan_in), 1/sqrt(fan_in)),
// hidden biases 0.1, last layer weights and biases U(-3e-3, 3e-3).
// (rlkit's fanin_init reads size[0] of PyTorch's out x in weight, i.e. the fan-out;
// we use the true fan-in, as the formula intends.)
template <typename Scalar>
class Mlp {
 public:
  using Mat = Matrix<Scalar>;

  static constexpr double kHiddenBiasInit = 0.1;
  static constexpr double kLastLayerInit = 3e-3;

  Mlp(const std::vector<Index>& widths, std::mt19937_64& rng);

  const Mat& forward(const ConstRef<Scalar>& x);
  // Accumulates parameter gradients and returns dX (unless input_grad is false, which
  // skips the first layer's input product; the returned buffer is then stale).
  const Mat& backward(const ConstRef<Scalar>& dy, bool input_grad = true);
  void zeroGrad();

  // Every layer's W then b, input layer first.
  ParamList<Scalar> params();

  Index inFeatures() const { return linears_.front().inFeatures(); }
  Index outFeatures() const { return linears_.back().outFeatures(); }
  const std::vector<Index>& widths() const { return widths_; }
  std::vector<Linear<Scalar>>& layers() { return linears_; }
  const std::vector<Linear<Scalar>>& layers() const { return linears_; }
  const Mat& output() const { return linears_.back().output(); }
  // What hidden layer i's ReLU saw at the last forward: its Linear's output. Its sign is
  // the ReLU's mask.
  const Mat& activationInput(std::size_t i) const { return linears_[i].output(); }

 private:
  std::vector<Index> widths_;
  std::vector<Linear<Scalar>> linears_;
  // The ReLUs run inside the Linears: hidden_[i] is linears_[i]'s output after its ReLU,
  // masked_[i] the gradient through that ReLU.
  std::vector<Mat> hidden_, masked_;
};

}  // namespace cemrl::nn
