#include "cemrl/train/relabeler.h"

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

}  // namespace cemrl
