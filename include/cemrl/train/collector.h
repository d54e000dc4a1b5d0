#pragma once

#include <cstdint>
#include <random>

#include "cemrl/data/replay_buffer.h"
#include "cemrl/env/environment.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/config/cemrl_config.h"

namespace cemrl {

// The collection episodes of the epoch loop (paper Sec. 5.6, Algorithm 1): on training
// tasks, the policy acts with samples on [s; z] and every transition goes into the replay
// buffer. Subclasses say only where z comes from: CemrlCollector infers it online from
// the running episode, PearlCollector samples one per episode from other episodes of the
// same task.
class Collector {
 public:
  virtual ~Collector() = default;

  // `episodes` episodes of at most `steps` steps (the env may end one sooner) with
  // `model`, into `buffer`; counts model.env_steps. Returns their mean return (0 for
  // none).
  virtual double collect(int episodes, int steps, CemrlModel& model, ReplayBuffer& buffer) = 0;

  // Episodes started so far; they are numbered from 1, and the number seeds the
  // episode's reset (run_seeds.h). Checkpointed: a resumed run numbers on.
  uint64_t episodesCollected() const { return episodes_collected_; }
  void setEpisodesCollected(uint64_t episodes) { episodes_collected_ = episodes; }

 protected:
  // config, env and rng stay the caller's and must outlive the collector; rng is the
  // trainer's stream, which collection shares with the updates.
  Collector(const CemrlConfig& config, Environment& env, std::mt19937_64& rng);

  // The number of the episode about to start.
  uint64_t nextEpisode() { return ++episodes_collected_; }

  // The one step-and-store path: from the reset transition `t` until the env ends the
  // episode or `steps` steps, the policy samples an action on [s; z] with z from
  // latent(); each transition is stored under `episode`, counted in model.env_steps
  // and passed to observed(). A diverged step ends the episode unstored: its next
  // state is no real successor. Returns the episode's return.
  double runEpisode(uint64_t episode, const Transition* t, int steps, CemrlModel& model,
                    ReplayBuffer& buffer);

  // Writes the z to act on next (latent_dim x 1).
  virtual void latent(Eigen::Ref<Eigen::MatrixXf> z) = 0;
  // A transition just stored.
  virtual void observed(const Transition& transition) { (void)transition; }

  const CemrlConfig& config_;
  Environment& env_;
  std::mt19937_64& rng_;

 private:
  uint64_t episodes_collected_ = 0;
  Eigen::MatrixXf obs_z_;
  Eigen::VectorXd action_;
};

}  // namespace cemrl
