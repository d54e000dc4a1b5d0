#pragma once

#include <vector>

#include "cemrl/data/replay_buffer.h"
#include "cemrl/eigen_core.h"
#include "cemrl/model/sac.h"

namespace cemrl {

// Fills SAC's minibatch from replay slots: the released one-step target, each sample's
// own transition with not_done = 0 only at a terminal (a truncation still bootstraps).
struct SacBatchConfig {
  bool same_next_z = true;  // train.next_z: same
};

class SacBatchBuilder {
 public:
  explicit SacBatchBuilder(const SacBatchConfig& config) : config_(config) {}

  // One column per slot; batch must be sized for slots.size() samples. The true task
  // parameter of each sample and of its target's state land in task() and nextTask()
  // (the oracle ablation reads them).
  void fill(const ReplayBuffer& buffer, const std::vector<int>& slots, SacBatch<float>& batch);

  const Eigen::RowVectorXf& task() const { return task_; }
  const Eigen::RowVectorXf& nextTask() const { return next_task_; }

 private:
  SacBatchConfig config_;
  Eigen::RowVectorXf task_, next_task_;
};

}  // namespace cemrl
