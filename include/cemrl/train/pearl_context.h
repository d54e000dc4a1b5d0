#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <unordered_map>
#include <vector>

#include "cemrl/eigen_core.h"

#include "cemrl/data/replay_buffer.h"

namespace cemrl {

// The context of the PEARL-style mode (train.context_mode: pearl): for a transition of
// episode e on task i, a set of T transitions drawn uniformly (with replacement, as
// PEARL's context batches are) from the buffer's transitions of the OTHER episodes of
// task i. PEARL keeps one buffer per task; here the common buffer is grouped by the task
// the trainer knows each stationary episode had. Never the transition's own episode: at
// few-shot test time the posterior of an episode comes from earlier episodes only, and
// training on the same kind of context is what keeps the two distributions alike.
//
// The result has ReplayBuffer::gatherContexts's layout (input_dim x (T*B), mask T x B),
// so the existing encoder reads it unchanged: its per-class fusion is already a product
// of Gaussian factors over the masked set, i.e. PEARL's permutation-invariant posterior
// q(z|c) ~ prod_n Psi(z|c_n) when K = 1. A target whose task has no other episode gets an
// empty (all-masked) context: the prior.
class PearlContext {
 public:
  // Groups the buffer's transitions by task. `episode_task` maps episode ids to task
  // indices; transitions of episodes missing from it are left out.
  void index(const ReplayBuffer& buffer, const std::unordered_map<uint64_t, int>& episode_task);

  // Task of an indexed episode, -1 when it has no stored transition or no known task.
  int taskOf(uint64_t episode) const;
  // Transitions of `task` outside `exclude_episode` (0 for an unknown task).
  int available(int task, uint64_t exclude_episode) const;
  // Slots whose own context would not be empty (their task has another episode).
  const std::vector<int>& eligibleSlots() const { return eligible_; }

  // Context of one episode of `task` (exclude_episode: that episode's id, or 0 for one
  // not in the buffer yet): features (featureDim x T) and mask (T x 1), filled at
  // block column `b` of the given matrices (they must be sized already).
  void drawInto(const ReplayBuffer& buffer, int task, uint64_t exclude_episode, int T,
                std::mt19937_64& rng, Eigen::MatrixXf& features, Eigen::MatrixXf& mask,
                Eigen::Index b = 0) const;
  // Contexts of target slots: target b's from its task's other episodes.
  void gather(const ReplayBuffer& buffer, const std::vector<int>& targets, int T,
              std::mt19937_64& rng, Eigen::MatrixXf& features, Eigen::MatrixXf& mask) const;

 private:
  struct TaskSlots {
    std::vector<int> slots;                          // grouped by episode, episodes in id order
    std::map<uint64_t, std::pair<int, int>> ranges;  // episode -> [begin, end) in slots
  };
  const TaskSlots* find(int task) const;

  std::map<int, TaskSlots> tasks_;
  std::unordered_map<uint64_t, int> episode_task_;  // indexed episodes only
  std::vector<int> eligible_;
  mutable std::vector<int> draw_;
  mutable Eigen::MatrixXf one_;
};

}  // namespace cemrl
