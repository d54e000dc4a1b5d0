#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "cemrl/nn/types.h"

namespace cemrl {

// SAC's settings (model/sac.h), in config/ so that CemrlConfig and its parser
// sit below the model and the trainer they configure.
struct SacConfig {
  nn::Index obs_dim = 0;
  nn::Index latent_dim = 0;  // z; may be 0 (plain SAC)
  nn::Index action_dim = 0;
  std::vector<nn::Index> hidden_sizes = {300, 300, 300};  // policy and both critics
  double policy_lr = 3e-4;
  double q_lr = 3e-4;
  double alpha_lr = 3e-4;
  double gamma = 0.99;
  double tau = 5e-3;
  std::optional<double> target_entropy;  // unset: -action_dim (initialTargetEntropy)
  double initial_log_alpha = 0.0;
  std::uint64_t seed = 0;  // network initialisation
  // Threads of update(): 2 runs the two critics' work side by side (nn::TaskPair); the
  // result is the same to the bit as with 1.
  int threads = 1;

  // The target the temperature starts from: target_entropy, else -action_dim.
  double initialTargetEntropy() const {
    return target_entropy.value_or(-static_cast<double>(action_dim));
  }
};

}  // namespace cemrl
