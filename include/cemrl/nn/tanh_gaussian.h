#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// SAC policy head (rlkit's TanhGaussianPolicy): from mean and log_std (A x B) and
// given standard-normal noise eps, the reparameterised action
//   u = mean + sigma * eps,  sigma = exp(clamp(log_std, -20, 2)),  a = tanh(u),
// and its log-density (1 x B)
//   log pi(a|s) = sum_i [ -eps_i^2/2 - log sigma_i - log(2 pi)/2 - log(1 - a_i^2) ],
// with log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), exact and finite for any u
// (rlkit used log(1 - a^2 + 1e-6) instead). backward takes dL/da and dL/dlogpi and
// gives dL/dmean and dL/dlog_std; the latter is zero where the clamp is active.
template <typename Scalar>
class TanhGaussian {
 public:
  using Mat = Matrix<Scalar>;
  using Row = RowVector<Scalar>;

  static constexpr double kLogStdMin = -20.0;
  static constexpr double kLogStdMax = 2.0;

  // Stochastic action; returns a, log pi is in logProb().
  const Mat& forward(const ConstRef<Scalar>& mean, const ConstRef<Scalar>& log_std,
                     const ConstRef<Scalar>& eps);
  void backward(const ConstRef<Scalar>& d_action, const Eigen::Ref<const Row>& d_log_prob);

  // Deterministic mode a = tanh(mean) for evaluation (no log-density, no backward);
  // its own buffer, so the stochastic state above is left intact.
  const Mat& deterministic(const ConstRef<Scalar>& mean);

  const Mat& action() const { return action_; }
  const Row& logProb() const { return log_prob_; }
  const Mat& preTanh() const { return u_; }
  const Mat& stdDev() const { return sigma_; }
  const Mat& meanGrad() const { return d_mean_; }
  const Mat& logStdGrad() const { return d_log_std_; }

 private:
  Mat eps_, sigma_, u_, action_, terms_, mode_;
  Mat in_range_;  // 1 where log_std is inside the clamp, else 0
  Row log_prob_;
  Mat d_u_, d_mean_, d_log_std_;
};

}  // namespace cemrl::nn
