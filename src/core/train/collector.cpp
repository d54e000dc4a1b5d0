#include "cemrl/train/collector.h"

namespace cemrl {

Collector::Collector(const CemrlConfig& config, Environment& env, std::mt19937_64& rng)
    : config_(config),
      env_(env),
      rng_(rng),
      obs_z_(env.observationDim() + config.encoder.latent_dim, 1),
      action_(env.actionDim()) {}

double Collector::runEpisode(uint64_t episode, const Transition* t, int steps, CemrlModel& model,
                             ReplayBuffer& buffer) {
  const int O = env_.observationDim(), D = config_.encoder.latent_dim;
  double episode_return = 0;
  for (int k = 0; k < steps && !env_.episodeOver(); ++k) {
    obs_z_.topRows(O) = t->next_state.cast<float>();
    latent(obs_z_.bottomRows(D));
    action_ = model.sac().act(obs_z_, false, rng_).cast<double>();
    t = &env_.step(action_);
    episode_return += t->reward;
    if (t->diverged) break;
    buffer.add(episode, t->step, t->state.cast<float>(), t->action.cast<float>(),
               static_cast<float>(t->reward), t->next_state.cast<float>(), t->done,
               static_cast<float>(t->task.params[0]),
               config_.env.tasks.baseTaskIndex(t->task.family));
    observed(*t);
    ++model.env_steps;
  }
  return episode_return;
}

}  // namespace cemrl
