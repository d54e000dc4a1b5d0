#include "cemrl/train/relabeler.h"

#include <map>
#include <stdexcept>
#include <string>

namespace cemrl {

Relabeler::Relabeler(int batch_size) : batch_size_(batch_size) {
  if (batch_size < 1) {
    throw std::invalid_argument("Relabeler: batch size must be >= 1, not " +
                                std::to_string(batch_size));
  }
}

void Relabeler::relabel(ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                        const Normalizer& normalizer) {
  const int T = encoder.config().context_length;
  for (int start = 0; start < buffer.size(); start += batch_size_) {
    const int n = std::min(batch_size_, buffer.size() - start);
    slots_.resize(n);
    for (int i = 0; i < n; ++i) slots_[i] = buffer.slot(start + i);
    if (encoder.encodesColumnsExactly(static_cast<Eigen::Index>(T) * n)) {
      transitionsBatch(buffer, encoder, normalizer);
    } else {
      windowsBatch(buffer, encoder, normalizer);
    }
    writeLatents(buffer, encoder);
  }
}

void Relabeler::relabelByWindows(ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                                 const Normalizer& normalizer) {
  for (int start = 0; start < buffer.size(); start += batch_size_) {
    const int n = std::min(batch_size_, buffer.size() - start);
    slots_.resize(n);
    for (int i = 0; i < n; ++i) slots_[i] = buffer.slot(start + i);
    windowsBatch(buffer, encoder, normalizer);
    writeLatents(buffer, encoder);
  }
}

void Relabeler::windowsBatch(const ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                             const Normalizer& normalizer) {
  buffer.gatherContexts(slots_, encoder.config().context_length, contexts_, mask_);
  normalizer.applyMasked(contexts_, mask_);
  encoder.forward(contexts_, mask_);
}

void Relabeler::transitionsBatch(const ReplayBuffer& buffer, GmmEncoder<float>& encoder,
                                 const Normalizer& normalizer) {
  const int T = encoder.config().context_length;
  const int n = static_cast<int>(slots_.size());
  if (static_cast<int>(column_of_slot_.size()) != buffer.capacity()) {
    column_of_slot_.assign(buffer.capacity(), -1);
  }
  // The windows as gatherContexts walks them (newest entry first), each entry naming its
  // transition's column instead of holding its features.
  distinct_.clear();
  entry_column_.resize(static_cast<std::size_t>(T) * n);
  mask_.resize(T, n);
  for (int b = 0; b < n; ++b) {
    int j = buffer.previousSlot(slots_[b]);
    for (int k = T - 1; k >= 0; --k) {
      const std::size_t e = static_cast<std::size_t>(b) * T + k;
      if (j < 0) {
        entry_column_[e] = -1;
        mask_(k, b) = 0.0f;
        continue;
      }
      int& column = column_of_slot_[j];
      if (column < 0) {
        column = static_cast<int>(distinct_.size());
        distinct_.push_back(j);
      }
      entry_column_[e] = column;
      mask_(k, b) = 1.0f;
      j = buffer.previousSlot(j);
    }
  }
  const int padding = static_cast<int>(distinct_.size());
  buffer.gatherFeatures(distinct_, features_);
  normalizer.apply(features_);  // elementwise: each column's bits as inside applyMasked's
  features_.conservativeResize(Eigen::NoChange, padding + 1);
  features_.col(padding).setZero();  // a padded entry, as applyMasked leaves it
  for (int s : distinct_) column_of_slot_[s] = -1;

  const Eigen::Index columns = static_cast<Eigen::Index>(T) * n;
  encoder.encodeHidden(features_, columns, distinct_hidden_);
  window_hidden_.resize(distinct_hidden_.rows(), columns);
  for (Eigen::Index e = 0; e < columns; ++e) {
    const int column = entry_column_[e];
    window_hidden_.col(e) = distinct_hidden_.col(column < 0 ? padding : column);
  }
  encoder.forwardFromHidden(window_hidden_, mask_);
}

void Relabeler::writeLatents(ReplayBuffer& buffer, const GmmEncoder<float>& encoder) const {
  const int D = encoder.config().latent_dim;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const Eigen::Index b = static_cast<Eigen::Index>(i);
    const int k = encoder.mostLikelyClass(b);
    buffer.latents().col(slots_[i]) = encoder.means().block(k * D, b, D, 1);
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
