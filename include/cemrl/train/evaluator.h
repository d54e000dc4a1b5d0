#pragma once

#include <functional>
#include <vector>

#include "cemrl/env/environment.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/model/task_inference.h"
#include "cemrl/model/latent_ablation.h"

namespace cemrl {

// Ticks of one base task (cheetah-mixed-tasks), and where the belief put them.
struct BaseTaskStats {
  TaskFamily family = TaskFamily::GoalVelocity;
  long ticks = 0;
  double mean_reward = 0.0;  // per tick
  // Ticks on which each encoder class was the most likely one (K entries): the belief's
  // classes separate the base tasks when each base task has its own dominant class.
  std::vector<long> most_likely_class;
};

struct EvalStats {
  int episodes = 0;
  double mean_return = 0.0;
  // Velocity tasks only (NaN otherwise):
  double velocity_error = 0.0;  // mean |v - v_goal|, ticks right after a change left out
  // Share of those ticks within tolerance of the goal: a goal reached once and then lost
  // (held just outside tolerance) still counts as settled, this shows it.
  double within_fraction = 0.0;
  double settle_ticks = 0.0;    // mean ticks after a change until within tolerance
  double settled_fraction = 0.0;  // changes (and episode starts) that settled at all
  int changes = 0;              // changes to a velocity task (episode starts count as one)
  // Direction tasks with several encoder classes, over the ticks more than
  // eval.exclude_after_change after each start and flip: per direction (ascending) the
  // class most often the most likely one, and the share of that direction's ticks it
  // has; the share of all those ticks on their direction's class (NaN otherwise); and
  // whether the directions' classes differ. Merged classes (both directions on one
  // class) can score well and still leave the task to the state alone.
  std::vector<double> directions;
  std::vector<int> direction_class;
  std::vector<double> direction_class_share;
  double class_accuracy = 0.0;
  bool classes_separated = false;
  // One entry per base task of the environment, in config order.
  std::vector<BaseTaskStats> base_tasks;
};

// What one evaluation tick looked like, for plots and the CLI's trace output.
struct EvalTick {
  int episode = 0;
  const Transition* transition = nullptr;
  const Belief* belief = nullptr;  // the belief the action was chosen on
  const Eigen::VectorXf* policy_z = nullptr;  // the z the policy saw: belief z, ablated
  uint64_t episode_seed = 0;  // the seed the episode was reset with (episodeSeed)
};

// First episode seed of cemrl_eval's default evaluation and of the trainer's per-epoch one
// with task switches: numbers from either, and from tests that use it, are the same
// episodes.
inline constexpr uint64_t kDefaultEvalSeed = 1000000;

// The evaluation protocol's episode seeds (docs/results.md, "Protocol"). Test episodes
// are seeded seed, seed + 1, ...: every reported number (kDefaultEvalSeed + e) stays the
// episodes it was. Episodes on the training tasks (model selection, cemrl_eval --tasks
// train) are seeded the same way with bit 63 set. For goal-direction and mixed task sets
// the two splits hold the same tasks, so the seed is all that tells a selection episode
// from a test one; with the split in bit 63 and every run's seeds kept below 2^63 (see
// checkEpisodeSeeds), no selection episode can be a test episode for any seed argument.
inline constexpr uint64_t kSelectionSeedBit = uint64_t{1} << 63;
// The largest number of consecutive seeds a run may use from `seed` without reaching
// 2^63 (0 when seed itself is too large).
uint64_t episodeSeedsAvailable(uint64_t seed);
// Throws std::invalid_argument, naming seed, count and the largest allowed seed, unless
// the `episodes` seeds seed ... seed + episodes - 1 all lie below 2^63.
void checkEpisodeSeeds(uint64_t seed, long long episodes);
// The reset seed of episode `episode` (0-based) of a run from `seed` on `split`'s tasks:
// seed + episode for Test, that with kSelectionSeedBit for Train. Throws
// std::invalid_argument where checkEpisodeSeeds(seed, episode + 1) does.
uint64_t episodeSeed(TaskSplit split, uint64_t seed, int episode);

// Evaluates a model zero-shot: deterministic policy (unless setStochastic), empty context
// at episode start, the belief inferred at every tick from the last T transitions, on the
// test tasks (unless setTaskSplit).
class Evaluator {
 public:
  // The policy sees z through config.ablation unless setAblation replaces it.
  Evaluator(const CemrlConfig& config, CemrlModel& model);

  // Evaluate with another ablation of the policy's z (cemrl_eval --ablation).
  void setAblation(const LatentAblationConfig& ablation);
  // Act with samples of the policy, as collection does, instead of tanh of its mean
  // (cemrl_eval --stochastic): shows whether the deterministic policy that the nodes use
  // lags the one SAC trained. The samples are seeded per episode from run()'s seed.
  void setStochastic(bool stochastic) { stochastic_ = stochastic; }
  // The tasks episodes are drawn from (test by default): picking a model on the training
  // tasks keeps the test tasks for the report (cemrl_eval --tasks train).
  void setTaskSplit(TaskSplit split) { split_ = split; }

  // `switching`: the task changes inside the episode (config.eval.switching), else
  // never. Episode e resets with episodeSeed(split, seed, e) (seed + e on the test
  // tasks); the ablation's noise and the stochastic policy's samples restart per episode
  // from that seed. Throws std::invalid_argument before any episode when the seeds would
  // reach 2^63 (checkEpisodeSeeds).
  EvalStats run(int episodes, bool switching, uint64_t seed,
                const std::function<void(const EvalTick&)>& on_tick = nullptr);
  // The same with the changes made by `trigger`: config.env.trigger evaluates as the
  // robot is trained and deployed (the continual-direction task's landmark).
  EvalStats run(int episodes, const TriggerConfig& trigger, uint64_t seed,
                const std::function<void(const EvalTick&)>& on_tick = nullptr);

 private:
  CemrlConfig config_;
  CemrlModel& model_;
  LatentAblation ablation_;
  bool stochastic_ = false;
  TaskSplit split_ = TaskSplit::Test;
};

}  // namespace cemrl
