#pragma once

#include <vector>

namespace cemrl {

// The task encoder's settings (model/gmm_encoder.h), in config/ so that CemrlConfig and its parser
// sit below the model and the trainer they configure.
struct EncoderConfig {
  int input_dim = 47;                    // [s, a, r, s'] of one context transition
  std::vector<int> hidden = {200, 200, 200};
  int num_classes = 1;                   // K base tasks
  int latent_dim = 1;                    // D
  int context_length = 10;               // T
  bool learned_prior = false;            // false: p(z|k) = N(k, prior_std^2)
  double prior_std = 0.5;
  double variance_floor = 1e-7;
  // Threads of a large forward/backward (training, relabelling): 1 or 2, the same result.
  int threads = 1;
};

}  // namespace cemrl
