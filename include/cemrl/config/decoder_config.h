#pragma once

#include <vector>

namespace cemrl {

// The MDP decoder's settings (model/decoder.h), in config/ so that CemrlConfig and its parser
// sit below the model and the trainer they configure.
struct DecoderConfig {
  int obs_dim = 20;
  int action_dim = 6;
  int latent_dim = 1;
  int state_dims = 20;  // leading (normalised) next-observation dims to predict
  std::vector<int> hidden = {200, 200};
  int threads = 1;  // 2: the two MLPs side by side (the same result)
};

}  // namespace cemrl
