#pragma once

#include <cstdint>
#include <random>

#include "cemrl/config/cemrl_config.h"
#include "cemrl/train/evaluator.h"

// Every random source of a training run derives from config.train.seed, so that a run is
// a function of its config (and, when resumed, of the checkpoint it resumed from). The
// numbers below are those of every run so far: changing one changes every run.
namespace cemrl::seeds {

// The trainer's own stream (collection's action samples, minibatches, ELBO noise).
inline uint64_t trainer(const CemrlConfig& config) { return config.train.seed; }

// The reset of collection episode `episode` (1, 2, ...): a function of the run seed and
// the episode's number alone, so that a resumed run draws the episodes it would have.
inline uint64_t collectionEpisode(const CemrlConfig& config, uint64_t episode) {
  return config.train.seed * 1000003ULL + episode;
}

// Evaluation episodes are the same every epoch: learning curves compare like with like.
inline constexpr uint64_t kEvalWithSwitches = kDefaultEvalSeed;
inline constexpr uint64_t kEvalFixedTask = 2000000;
inline constexpr uint64_t kEvalFewShot = 3000000;

// The ablation noise of a run (config.ablation): a function of the run seed and the
// ablation's own seed.
inline uint64_t ablation(const CemrlConfig& config) {
  std::seed_seq seq{config.train.seed, config.ablation.seed, uint64_t{0xab1a710}};
  std::mt19937_64 mixer(seq);
  return mixer();
}

}  // namespace cemrl::seeds
