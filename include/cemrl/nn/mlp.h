#pragma once

#include <random>
#include <vector>

#include "cemrl/nn/layer_norm.h"
#include "cemrl/nn/linear.h"
#include "cemrl/nn/param.h"
#include "cemrl/nn/relu.h"
#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Multilayer perceptron: widths {in, h1, ..., hk, out} give Linear layers with ReLU
// between them and a linear output (add an output activation layer outside).
// Initialised as in rlkit's Mlp: hidden weights U(-1/sqrt(fan_in), 1/sqrt(fan_in)),
// hidden biases 0.1, last layer weights and biases U(-3e-3, 3e-3).
// (rlkit's fanin_init reads size[0] of PyTorch's out x in weight, i.e. the fan-out;
// we use the true fan-in, as the formula intends.)
// With layer_norm, each hidden Linear is followed by a parameter-free LayerNorm before
// its ReLU (as in the layer-normalised critics of RLPD, Ball et al. 2023); the
// parameter list, and so checkpoints and Polyak updates, stay the same.
template <typename Scalar>
class Mlp {
 public:
  using Mat = Matrix<Scalar>;

  static constexpr double kHiddenBiasInit = 0.1;
  static constexpr double kLastLayerInit = 3e-3;

  Mlp(const std::vector<Index>& widths, std::mt19937_64& rng, bool layer_norm = false);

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
  bool hasLayerNorm() const { return !norms_.empty(); }
  // Hidden layer i's normalisation (only with layer_norm).
  const LayerNorm<Scalar>& layerNorm(std::size_t i) const { return norms_[i]; }
  // What hidden layer i's ReLU saw at the last forward: its Linear's output, or the
  // LayerNorm's with layer_norm. Its sign is the ReLU's mask.
  const Mat& activationInput(std::size_t i) const {
    return norms_.empty() ? linears_[i].output() : norms_[i].output();
  }

 private:
  std::vector<Index> widths_;
  std::vector<Linear<Scalar>> linears_;
  std::vector<LayerNorm<Scalar>> norms_;  // empty, or norms_[i] between linears_[i] and relus_[i]
  std::vector<ReLU<Scalar>> relus_;       // with layer_norm only: relus_[i] follows norms_[i]
  // Without layer_norm the ReLUs run inside the Linears: hidden_[i] is linears_[i]'s
  // output after its ReLU, masked_[i] the gradient through that ReLU.
  std::vector<Mat> hidden_, masked_;
};

}  // namespace cemrl::nn
