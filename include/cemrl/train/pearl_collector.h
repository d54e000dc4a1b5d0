#pragma once

#include <unordered_map>

#include "cemrl/train/collector.h"
#include "cemrl/train/pearl_context.h"

namespace cemrl {

// The PEARL baseline's collection (train.context_mode: pearl; paper Sec. 2.3.1): the
// collector picks a training task for train.pearl_episodes_per_task episodes in a row
// and remembers it; each episode acts on one z sampled from the posterior of a context
// drawn from that task's earlier episodes (the prior when there are none).
class PearlCollector : public Collector {
 public:
  // `episode_task` (episode -> task index) and `context` are the trainer's: the
  // reconstruction and relabelling draw their contexts from them too.
  PearlCollector(const CemrlConfig& config, Environment& env, std::mt19937_64& rng,
                 std::unordered_map<uint64_t, int>& episode_task, PearlContext& context);

  double collect(int episodes, int steps, CemrlModel& model, ReplayBuffer& buffer) override;

 private:
  void latent(Eigen::Ref<Eigen::MatrixXf> z) override { z = z_; }

  std::unordered_map<uint64_t, int>& episode_task_;
  PearlContext& context_;
  Eigen::MatrixXf features_, mask_;
  Eigen::VectorXf z_;  // of the running episode
};

}  // namespace cemrl
