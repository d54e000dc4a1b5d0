#include "cemrl/train/cemrl_collector.h"

#include "cemrl/train/run_seeds.h"

namespace cemrl {

CemrlCollector::CemrlCollector(const CemrlConfig& config, Environment& env, std::mt19937_64& rng,
                               LatentAblation& ablation)
    : Collector(config, env, rng), ablation_(ablation), task_(1) {}

double CemrlCollector::collect(int episodes, int steps, CemrlModel& model, ReplayBuffer& buffer) {
  env_.setTaskSplit(TaskSplit::Train);
  // The model may be another since the last call (a resume).
  inference_.emplace(model.encoder(), model.normalizer(), env_.observationDim(),
                     env_.actionDim());
  double total = 0;
  for (int e = 0; e < episodes; ++e) {
    const uint64_t episode = nextEpisode();
    const Transition* t = &env_.reset(seeds::collectionEpisode(config_, episode));
    inference_->reset();
    total += runEpisode(episode, t, steps, model, buffer);
  }
  return episodes ? total / episodes : 0.0;
}

void CemrlCollector::latent(Eigen::Ref<Eigen::MatrixXf> z) {
  z = inference_->infer().z;
  task_[0] = static_cast<float>(env_.currentTask().params[0]);
  ablation_.apply(z, task_);
}

void CemrlCollector::observed(const Transition& t) {
  inference_->observe(t.state.cast<float>(), t.action.cast<float>(), static_cast<float>(t.reward),
                      t.next_state.cast<float>());
}

}  // namespace cemrl
