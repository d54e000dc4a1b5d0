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
  // Throws std::invalid_argument unless batch_size >= 1.
  explicit Relabeler(int batch_size = 1024);
  // Targets in batches of batch_size in buffer order, each stored transition through the
  // encoder's hidden layers once per batch that reads it (GmmEncoder::encodeHidden: about
  // 1/T of relabelByWindows' products), the batch's windows then formed from those hidden
  // features at the columns relabelByWindows gives them (forwardFromHidden): the same
  // latents bit for bit, so training runs do not change. A batch whose hidden products
  // would not keep their bits (GmmEncoder::encodesColumnsExactly false: no float kernel
  // in the build, layers under its rows) runs as relabelByWindows runs it.
  void relabel(ReplayBuffer& buffer, GmmEncoder<float>& encoder, const Normalizer& normalizer);
  // The reference algorithm: every target's T-step context gathered and encoded whole
  // (GmmEncoder::forward), each stored transition once per window it is in. relabel's
  // fallback, and what the tests and bench/relabel_bench compare it with.
  void relabelByWindows(ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                        const Normalizer& normalizer);
  // Pearl mode: one z per episode, the posterior mean given a context drawn from the
  // other episodes of its task (the prior mean when there is none), as the policy acts
  // on one posterior per episode there. Episodes without a known task keep z = 0.
  void relabelByEpisode(ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                        const Normalizer& normalizer, const PearlContext& context,
                        std::mt19937_64& rng);

 private:
  // One batch, the targets in slots_: by whole windows, or from each transition's hidden
  // features; then the latents of the encoder's last forward written to the targets.
  void windowsBatch(const ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                    const Normalizer& normalizer);
  void transitionsBatch(const ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                        const Normalizer& normalizer);
  void writeLatents(ReplayBuffer& buffer, const GmmEncoder<float>& encoder) const;

  int batch_size_;
  std::vector<int> slots_;
  Eigen::MatrixXf contexts_, mask_;
  // transitionsBatch: the batch's distinct context transitions, the column of each in
  // features_ (-1 for none: reset after every batch), each window entry's column
  // (padding: the zero column after the distinct ones).
  std::vector<int> distinct_, column_of_slot_, entry_column_;
  Eigen::MatrixXf features_, distinct_hidden_, window_hidden_;
};

}  // namespace cemrl
