#include "cemrl/train/sac_batch_builder.h"

#include <stdexcept>
#include <string>

namespace cemrl {

SacBatchBuilder::SacBatchBuilder(const SacBatchConfig& config) : config_(config) {
  if (config.n_step < 1) {
    throw std::invalid_argument("train.n_step must be >= 1, got " + std::to_string(config.n_step));
  }
  if (!(config.gamma >= 0.0 && config.gamma <= 1.0)) {
    throw std::invalid_argument("SAC batch: gamma must lie in [0, 1]");
  }
}

void SacBatchBuilder::fill(const ReplayBuffer& buffer, const std::vector<int>& slots,
                           SacBatch<float>& batch) {
  const int B = static_cast<int>(slots.size());
  if (batch.obs.cols() != B) {
    throw std::invalid_argument("SAC batch sized for " + std::to_string(batch.obs.cols()) +
                                " samples, given " + std::to_string(B) + " slots");
  }
  task_.resize(B);
  next_task_.resize(B);
  const float gamma = static_cast<float>(config_.gamma);
  for (int b = 0; b < B; ++b) {
    const int s = slots[b];
    batch.obs.col(b) = buffer.states().col(s);
    batch.z.col(b) = buffer.latents().col(s);
    batch.action.col(b) = buffer.actions().col(s);
    // Walk on to the transition whose next state the target bootstraps from.
    int last = s;
    float reward = buffer.rewards()[s] - reward_offset_, discount = 1.0f;
    for (int k = 1; k < config_.n_step && !buffer.done(last); ++k) {
      const int j = buffer.nextSlot(last);
      if (j == last) break;  // the episode's last stored transition
      discount *= gamma;
      reward += discount * (buffer.rewards()[j] - reward_offset_);
      last = j;
    }
    batch.reward(0, b) = reward;
    batch.next_obs.col(b) = buffer.nextStates().col(last);
    batch.not_done(0, b) = buffer.done(last) ? 0.0f : discount;
    // The next state's z: by default the transition's own (train.next_z: same); with
    // next the stored z of the transition after `last`, what the policy would act on
    // there (its own z at the episode's last stored step).
    const int next = config_.same_next_z ? s : buffer.nextSlot(last);
    batch.next_z.col(b) = buffer.latents().col(next);
    task_[b] = buffer.taskParam(s);
    next_task_[b] = buffer.taskParam(next);
  }
}

}  // namespace cemrl
