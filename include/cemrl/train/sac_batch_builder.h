#pragma once

#include <vector>

#include "cemrl/data/replay_buffer.h"
#include "cemrl/eigen_core.h"
#include "cemrl/model/sac.h"

namespace cemrl {

// Fills SAC's minibatch from replay slots, with n-step targets when n_step > 1.
//
// n-step (not in the released code): reward = r_0 + gamma r_1 + ... + gamma^(m-1) r_(m-1)
// over the next m <= n transitions of the same episode, next_obs = the state after the
// last of them, and not_done = gamma^(m-1) (0 if that one ended the episode), so that
// Sac's target r + gamma * not_done * V(s') bootstraps with gamma^m. The chain stops
// early at the episode's last stored transition (a truncation still bootstraps) and at a
// terminal one. Why: with gamma 0.99 a reward reaches the value of a state 100 steps
// earlier only through 100 chained one-step targets, each behind a slow target network;
// n steps per target carry it n times as far per update. The returns are those of the
// actions the buffer holds (older policies'), a bias the one-step target does not have.
//
// Reward offset (train.reward_centering, not in the released code): every reward r of
// the sum becomes r - offset, with offset the buffer's mean reward. With no terminal
// states a constant shift moves every Q by offset / (1 - gamma) and leaves the policy's
// optimum alone, but the critics no longer have to grow that constant through a
// hundred chained targets, each behind the slow target network (Naik et al. 2024,
// "Reward centering").
struct SacBatchConfig {
  int n_step = 1;          // 1: the released one-step target
  double gamma = 0.99;     // SAC's discount (sac.gamma)
  bool same_next_z = true;  // train.next_z: same
};

class SacBatchBuilder {
 public:
  // Throws std::invalid_argument for n_step < 1 or gamma outside [0, 1].
  explicit SacBatchBuilder(const SacBatchConfig& config);

  // One column per slot; batch must be sized for slots.size() samples. The true task
  // parameter of each sample and of its target's state land in task() and nextTask()
  // (the oracle ablation reads them).
  void fill(const ReplayBuffer& buffer, const std::vector<int>& slots, SacBatch<float>& batch);

  // Subtracted from every reward from the next fill() on; 0 (the default) adds nothing.
  void setRewardOffset(float offset) { reward_offset_ = offset; }
  float rewardOffset() const { return reward_offset_; }

  const Eigen::RowVectorXf& task() const { return task_; }
  const Eigen::RowVectorXf& nextTask() const { return next_task_; }

 private:
  SacBatchConfig config_;
  float reward_offset_ = 0.0f;
  Eigen::RowVectorXf task_, next_task_;
};

}  // namespace cemrl
