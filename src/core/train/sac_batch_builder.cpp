#include "cemrl/train/sac_batch_builder.h"

#include <stdexcept>
#include <string>

namespace cemrl {

void SacBatchBuilder::fill(const ReplayBuffer& buffer, const std::vector<int>& slots,
                           SacBatch<float>& batch) {
  const int B = static_cast<int>(slots.size());
  if (batch.obs.cols() != B) {
    throw std::invalid_argument("SAC batch sized for " + std::to_string(batch.obs.cols()) +
                                " samples, given " + std::to_string(B) + " slots");
  }
  task_.resize(B);
  next_task_.resize(B);
  for (int b = 0; b < B; ++b) {
    const int s = slots[b];
    batch.obs.col(b) = buffer.states().col(s);
    batch.z.col(b) = buffer.latents().col(s);
    batch.action.col(b) = buffer.actions().col(s);
    batch.reward(0, b) = buffer.rewards()[s];
    batch.next_obs.col(b) = buffer.nextStates().col(s);
    batch.not_done(0, b) = buffer.done(s) ? 0.0f : 1.0f;
    // The next state's z: by default the transition's own (train.next_z: same); with
    // next the stored z of the transition after it, what the policy would act on there
    // (its own z at the episode's last stored step).
    const int next = config_.same_next_z ? s : buffer.nextSlot(s);
    batch.next_z.col(b) = buffer.latents().col(next);
    task_[b] = buffer.taskParam(s);
    next_task_[b] = buffer.taskParam(next);
  }
}

}  // namespace cemrl
