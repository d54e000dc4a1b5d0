#include "cemrl/train/evaluator.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>

namespace cemrl {

namespace {
// std::seed_seq keeps 32 bits of each value: {tag, episode_seed} alone would give a
// selection episode (bit 63 set) the ablation noise and policy samples of the test
// episode with the same low bits. The high word joins only where it is not zero, so
// every seed below 2^32 (all reported numbers) keeps the sequence it always had.
std::seed_seq seedSequence(uint64_t tag, uint64_t episode_seed) {
  const uint64_t high = episode_seed >> 32;
  if (high == 0) return std::seed_seq{tag, episode_seed};
  return std::seed_seq{tag, episode_seed, high};
}
}  // namespace

uint64_t episodeSeedsAvailable(uint64_t seed) {
  return seed < kSelectionSeedBit ? kSelectionSeedBit - seed : 0;
}

void checkEpisodeSeeds(uint64_t seed, long long episodes) {
  if (episodes < 0) {
    throw std::invalid_argument("episode count " + std::to_string(episodes) + " is negative");
  }
  if (static_cast<unsigned long long>(episodes) <= episodeSeedsAvailable(seed)) return;
  // Seeds from 2^63 up belong to the training tasks' episodes: a test run reaching them
  // could repeat a selection episode, a selection run there would wrap onto test seeds.
  // episodes >= 1 here (0 always fits), so the largest seed is at most 2^63 - 1.
  const std::string largest =
      std::to_string(kSelectionSeedBit - static_cast<unsigned long long>(episodes));
  throw std::invalid_argument(
      "seed " + std::to_string(seed) + " with " + std::to_string(episodes) +
      " episodes would use episode seeds from 2^63 = " + std::to_string(kSelectionSeedBit) +
      " up, which are kept apart for model selection on the training tasks (so that no "
      "selection episode is a test episode); the largest seed for " +
      std::to_string(episodes) + " episodes is " + largest);
}

uint64_t episodeSeed(TaskSplit split, uint64_t seed, int episode) {
  if (episode < 0) throw std::invalid_argument("episode " + std::to_string(episode) + " is negative");
  checkEpisodeSeeds(seed, static_cast<long long>(episode) + 1);
  const uint64_t s = seed + static_cast<uint64_t>(episode);
  return split == TaskSplit::Train ? (s | kSelectionSeedBit) : s;
}

Evaluator::Evaluator(const CemrlConfig& config, CemrlModel& model)
    : config_(config), model_(model), ablation_(config.ablation) {}

void Evaluator::setAblation(const LatentAblationConfig& ablation) {
  ablation_ = LatentAblation(ablation);
}

EvalStats Evaluator::run(int episodes, bool switching, uint64_t seed,
                         const std::function<void(const EvalTick&)>& on_tick) {
  return run(episodes, switching ? config_.eval.switching : TriggerConfig{TriggerMode::None},
             seed, on_tick);
}

EvalStats Evaluator::run(int episodes, const TriggerConfig& trigger, uint64_t seed,
                         const std::function<void(const EvalTick&)>& on_tick) {
  checkEpisodeSeeds(seed, episodes);
  EnvConfig ec = config_.env;
  if (config_.eval.episode_length > 0) ec.episode_length = config_.eval.episode_length;
  ec.trigger = trigger;
  Environment env(ec);
  env.setTaskSplit(split_);
  TaskInference inference(model_.encoder(), model_.normalizer(), env.observationDim(),
                          env.actionDim());
  const int O = env.observationDim(), D = config_.encoder.latent_dim;
  Eigen::MatrixXf obs_z(O + D, 1);
  Eigen::VectorXd action(env.actionDim());
  std::mt19937_64 action_rng(0);  // reseeded per episode when stochastic; the mean draws nothing
  const bool velocity = ec.tasks.includes(TaskFamily::GoalVelocity);
  const int K = config_.encoder.num_classes;
  const bool direction_classes =
      !ec.tasks.mixed() && ec.tasks.family == TaskFamily::GoalDirection && K > 1;
  std::map<double, std::vector<long>> class_ticks;  // direction -> ticks per likeliest class
  Eigen::VectorXf policy_z(D);
  Eigen::RowVectorXf task(1);

  EvalStats stats;
  const std::vector<TaskFamily> families = ec.tasks.baseTasks();
  for (TaskFamily f : families) {
    BaseTaskStats b;
    b.family = f;
    b.most_likely_class.assign(config_.encoder.num_classes, 0);
    stats.base_tasks.push_back(b);
  }
  double total_return = 0, error_sum = 0, settle_sum = 0;
  long error_count = 0, within_count = 0;
  int settled = 0;
  for (int e = 0; e < episodes; ++e) {
    // On the test tasks seed + e, as every reported number was measured.
    const uint64_t episode_seed = episodeSeed(split_, seed, e);
    const Transition* t = &env.reset(episode_seed);
    inference.reset();
    if (ablation_.active()) {
      std::seed_seq seq = seedSequence(ablation_.config().seed, episode_seed);
      std::mt19937_64 mixer(seq);
      ablation_.seed(mixer());
    }
    if (stochastic_) {
      // Its own stream, apart from the env's (episode_seed) and the ablation's.
      std::seed_seq seq = seedSequence(0x5ac, episode_seed);
      action_rng.seed(seq);
    }
    double episode_return = 0;
    // Settling: ticks since the last change, and a short moving average of |v - goal|.
    int since_change = 0;
    bool settled_now = false;
    std::deque<double> recent;
    Task goal = t->task;
    if (goal.family == TaskFamily::GoalVelocity) ++stats.changes;
    double direction = goal.params.empty() ? 0.0 : goal.params[0];
    int since_flip = 0;
    while (!env.episodeOver()) {
      const Belief& belief = inference.infer();
      policy_z = belief.z;
      task[0] = static_cast<float>(env.currentTask().params[0]);
      ablation_.apply(policy_z, task);
      obs_z.topRows(O) = t->next_state.cast<float>();
      obs_z.bottomRows(D) = policy_z;
      action = model_.sac().act(obs_z, !stochastic_, action_rng).cast<double>();
      t = &env.step(action);
      if (on_tick) on_tick(EvalTick{e, t, &belief, &policy_z, episode_seed});
      episode_return += t->reward;
      for (BaseTaskStats& b : stats.base_tasks) {
        if (b.family != t->task.family) continue;
        ++b.ticks;
        b.mean_reward += t->reward;  // a sum until the end
        ++b.most_likely_class[belief.most_likely_class];
      }
      if (!t->diverged) {
        inference.observe(t->state.cast<float>(), t->action.cast<float>(),
                          static_cast<float>(t->reward), t->next_state.cast<float>());
      }
      if (direction_classes) {
        if (t->task.params[0] != direction) {
          direction = t->task.params[0];
          since_flip = 0;
        }
        if (++since_flip > config_.eval.exclude_after_change) {
          std::vector<long>& counts = class_ticks[direction];
          counts.resize(K, 0);
          ++counts[belief.most_likely_class];
        }
      }
      if (!velocity) continue;
      if (t->task.family != goal.family || t->task.params != goal.params) {
        goal = t->task;
        since_change = 0;
        settled_now = false;
        recent.clear();
        if (goal.family == TaskFamily::GoalVelocity) ++stats.changes;
      }
      // Rollover and stand-up ticks (mixed tasks) have no velocity to track.
      if (goal.family != TaskFamily::GoalVelocity) continue;
      ++since_change;
      const double err = std::abs(t->forward_velocity - goal.params[0]);
      recent.push_back(err);
      if (static_cast<int>(recent.size()) > config_.eval.settle_window) recent.pop_front();
      double avg = 0;
      for (double r : recent) avg += r;
      avg /= recent.size();
      if (!settled_now && static_cast<int>(recent.size()) == config_.eval.settle_window &&
          avg < config_.eval.tolerance) {
        settled_now = true;
        ++settled;
        settle_sum += since_change;
      }
      if (since_change > config_.eval.exclude_after_change) {
        error_sum += err;
        ++error_count;
        if (err < config_.eval.tolerance) ++within_count;
      }
    }
    total_return += episode_return;
    ++stats.episodes;
  }
  for (BaseTaskStats& b : stats.base_tasks) {
    b.mean_reward = b.ticks ? b.mean_reward / b.ticks : std::numeric_limits<double>::quiet_NaN();
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  stats.mean_return = stats.episodes ? total_return / stats.episodes : nan;
  stats.velocity_error = velocity && error_count ? error_sum / error_count : nan;
  stats.within_fraction = velocity && error_count ? double(within_count) / error_count : nan;
  stats.settle_ticks = velocity && settled ? settle_sum / settled : nan;
  stats.settled_fraction = velocity && stats.changes ? double(settled) / stats.changes : nan;
  long on_class = 0, class_total = 0;
  std::set<int> classes;
  for (const auto& [d, counts] : class_ticks) {
    const auto top = std::max_element(counts.begin(), counts.end());
    const long ticks = std::accumulate(counts.begin(), counts.end(), 0L);
    stats.directions.push_back(d);
    stats.direction_class.push_back(static_cast<int>(top - counts.begin()));
    stats.direction_class_share.push_back(double(*top) / ticks);
    classes.insert(stats.direction_class.back());
    on_class += *top;
    class_total += ticks;
  }
  stats.class_accuracy = class_total ? double(on_class) / class_total : nan;
  stats.classes_separated = class_ticks.size() > 1 && classes.size() == class_ticks.size();
  return stats;
}

}  // namespace cemrl
