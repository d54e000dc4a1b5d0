#pragma once

#include <optional>

#include "cemrl/model/task_inference.h"
#include "cemrl/train/collector.h"
#include "cemrl/model/latent_ablation.h"

namespace cemrl {

// CEMRL's collection (paper Sec. 5.2): each episode on a random training task (which
// may change inside it), z inferred every step from the episode's last T transitions,
// as the nodes do at run time, then passed through the run's ablation (config.ablation),
// the policy's view of z in collection and SAC updates alike.
class CemrlCollector : public Collector {
 public:
  // `ablation` is the trainer's: its noise stream runs on through the SAC updates.
  CemrlCollector(const CemrlConfig& config, Environment& env, std::mt19937_64& rng,
                 LatentAblation& ablation);

  double collect(int episodes, int steps, CemrlModel& model, ReplayBuffer& buffer) override;

 private:
  void latent(Eigen::Ref<Eigen::MatrixXf> z) override;
  void observed(const Transition& transition) override;

  LatentAblation& ablation_;
  std::optional<TaskInference> inference_;  // on the encoder of the model collecting
  Eigen::RowVectorXf task_;                 // the true task parameter, for the oracle
};

}  // namespace cemrl
