#include "cemrl/train/pearl_collector.h"

#include <cmath>
#include <stdexcept>

#include "cemrl/train/run_seeds.h"

namespace cemrl {

PearlCollector::PearlCollector(const CemrlConfig& config, Environment& env, std::mt19937_64& rng,
                               std::unordered_map<uint64_t, int>& episode_task,
                               PearlContext& context)
    : Collector(config, env, rng),
      episode_task_(episode_task),
      context_(context),
      z_(config.encoder.latent_dim) {}

double PearlCollector::collect(int episodes, int steps, CemrlModel& model, ReplayBuffer& buffer) {
  env_.setTaskSplit(TaskSplit::Train);
  const int D = config_.encoder.latent_dim, T = config_.encoder.context_length;
  features_.resize(buffer.featureDim(), T);
  mask_.resize(T, 1);
  // One per call: a distribution keeps the second value of each pair it draws, and the
  // runs so far started every epoch's collection without one.
  std::normal_distribution<float> normal(0.0f, 1.0f);
  double total = 0;
  for (int e = 0; e < episodes;) {
    const Task task = env_.taskSet().draw(TaskSplit::Train, rng_);
    if (task.index < 0) throw std::logic_error("pearl collection: a task without an index");
    for (int r = 0; r < config_.train.pearl_episodes_per_task && e < episodes; ++r, ++e) {
      const uint64_t episode = nextEpisode();
      const Transition* t = &env_.reset(seeds::collectionEpisode(config_, episode), task);
      episode_task_[episode] = task.index;
      // One posterior per episode from the task's earlier episodes (this group's too).
      context_.index(buffer, episode_task_);
      context_.drawInto(buffer, task.index, episode, T, rng_, features_, mask_);
      model.normalizer().applyMasked(features_, mask_);
      model.encoder().forward(features_, mask_);
      for (int d = 0; d < D; ++d) {
        z_[d] = model.encoder().means()(d, 0) +
                std::sqrt(model.encoder().variances()(d, 0)) * normal(rng_);
      }
      total += runEpisode(episode, t, steps, model, buffer);
    }
  }
  return episodes ? total / episodes : 0.0;
}

}  // namespace cemrl
