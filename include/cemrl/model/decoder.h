#pragma once

#include <random>
#include <vector>

#include "cemrl/config/decoder_config.h"
#include "cemrl/nn/mlp.h"
#include "cemrl/nn/task_pair.h"

namespace cemrl {

// The MDP decoder (paper Sec. 5.5): two independent MLPs on [s, a, z], one for the
// first state_dims dims of the next state, one for the reward. Only z needs an input
// gradient: the encoder is trained through it.
template <typename Scalar>
class Decoder {
 public:
  using Mat = nn::Matrix<Scalar>;

  Decoder(const DecoderConfig& config, std::mt19937_64& rng);

  // s: obs x M, a: action x M, z: latent x M.
  void forward(const nn::ConstRef<Scalar>& s, const nn::ConstRef<Scalar>& a,
               const nn::ConstRef<Scalar>& z);
  // Accumulates parameter gradients; returns dL/dz (latent x M).
  const Mat& backward(const nn::ConstRef<Scalar>& d_state, const nn::ConstRef<Scalar>& d_reward);
  void zeroGrad();

  const Mat& statePrediction() const { return state_net_.output(); }
  const Mat& rewardPrediction() const { return reward_net_.output(); }
  nn::ParamList<Scalar> params();
  const DecoderConfig& config() const { return config_; }
  void setThreads(int threads);  // 1 or 2
  int threads() const { return pair_.threads(); }

 private:
  DecoderConfig config_;
  nn::Mlp<Scalar> state_net_, reward_net_;
  nn::TaskPair pair_;
  Mat input_, d_z_;
};

}  // namespace cemrl
