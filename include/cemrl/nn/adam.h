#pragma once

#include <cstdint>
#include <vector>

#include "cemrl/nn/param.h"
#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Adam with bias correction, in PyTorch's form (as rlkit used it):
//   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2,
//   p -= lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
// The moments are stored per parameter tensor, in the order of the list, and are
// exposed (with the step count) so a checkpoint can save and restore them.
template <typename Scalar>
class Adam {
 public:
  using Mat = Matrix<Scalar>;

  explicit Adam(ParamList<Scalar> params, double lr = 3e-4, double beta1 = 0.9,
                double beta2 = 0.999, double eps = 1e-8);

  // One update from the gradients currently stored in the parameters.
  void step();
  void zeroGrad() { zeroGrads(params_); }

  double learningRate() const { return lr_; }
  void setLearningRate(double lr) { lr_ = lr; }
  const ParamList<Scalar>& params() const { return params_; }

  // Checkpoint state. Restoring with shapes that do not match the parameters throws.
  std::int64_t stepCount() const { return step_; }
  const std::vector<Mat>& firstMoments() const { return m_; }
  const std::vector<Mat>& secondMoments() const { return v_; }
  void setState(std::int64_t step, const std::vector<Mat>& m, const std::vector<Mat>& v);

 private:
  ParamList<Scalar> params_;
  double lr_, beta1_, beta2_, eps_;
  std::int64_t step_ = 0;
  std::vector<Mat> m_, v_;
};

}  // namespace cemrl::nn
