#pragma once

#include "cemrl/data/normalizer.h"
#include "cemrl/data/replay_buffer.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/train/pearl_context.h"

namespace cemrl {

// Recomputes the task code z of every stored transition with the current encoder: the
// mean of the most likely class given the transition's own T-step context, exactly what
// the policy sees when it acts in that state.
class Relabeler {
 public:
  explicit Relabeler(int batch_size = 1024) : batch_size_(batch_size) {}
  void relabel(ReplayBuffer& buffer, GmmEncoder<float>& encoder, const Normalizer& normalizer);
  // Pearl mode: one z per episode, the posterior mean given a context drawn from the
  // other episodes of its task (the prior mean when there is none), as the policy acts
  // on one posterior per episode there. Episodes without a known task keep z = 0.
  void relabelByEpisode(ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                        const Normalizer& normalizer, const PearlContext& context,
                        std::mt19937_64& rng);

 private:
  int batch_size_;
  std::vector<int> slots_;
  Eigen::MatrixXf contexts_, mask_;
};

}  // namespace cemrl
