#include "cemrl/train/relabeler.h"

#include <map>

namespace cemrl {

void Relabeler::relabel(ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                        const Normalizer& normalizer) {
  const int T = encoder.config().context_length;
  const int D = encoder.config().latent_dim;
  for (int start = 0; start < buffer.size(); start += batch_size_) {
    const int n = std::min(batch_size_, buffer.size() - start);
    slots_.resize(n);
    for (int i = 0; i < n; ++i) slots_[i] = buffer.slot(start + i);
    buffer.gatherContexts(slots_, T, contexts_, mask_);
    normalizer.applyMasked(contexts_, mask_);
    encoder.forward(contexts_, mask_);
    for (int i = 0; i < n; ++i) {
      const int k = encoder.mostLikelyClass(i);
      buffer.latents().col(slots_[i]) = encoder.means().block(k * D, i, D, 1);
    }
  }
}

void Relabeler::relabelByEpisode(ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                                 const Normalizer& normalizer, const PearlContext& context,
                                 std::mt19937_64& rng) {
  const int T = encoder.config().context_length;
  const int D = encoder.config().latent_dim;
  // Episodes in id order, so that the draws are a function of the seed.
  std::map<uint64_t, std::vector<int>> episodes;
  for (int i = 0; i < buffer.size(); ++i) {
    const int s = buffer.slot(i);
    if (context.taskOf(buffer.episode(s)) >= 0) episodes[buffer.episode(s)].push_back(s);
  }
  std::vector<const std::vector<int>*> chunk;
  auto flush = [&]() {
    const Eigen::Index n = static_cast<Eigen::Index>(chunk.size());
    contexts_.resize(buffer.featureDim(), n * T);
    mask_.resize(T, n);
    for (Eigen::Index b = 0; b < n; ++b) {
      const uint64_t episode = buffer.episode(chunk[b]->front());
      context.drawInto(buffer, context.taskOf(episode), episode, T, rng, contexts_, mask_, b);
    }
    normalizer.applyMasked(contexts_, mask_);
    encoder.forward(contexts_, mask_);
    for (Eigen::Index b = 0; b < n; ++b) {
      for (int s : *chunk[b]) buffer.latents().col(s) = encoder.means().block(0, b, D, 1);
    }
    chunk.clear();
  };
  for (const auto& entry : episodes) {
    chunk.push_back(&entry.second);
    if (static_cast<int>(chunk.size()) == batch_size_) flush();
  }
  if (!chunk.empty()) flush();
}

}  // namespace cemrl
