#include "cemrl/train/evaluator.h"

#include <cmath>
#include <deque>
#include <limits>

namespace cemrl {

Evaluator::Evaluator(const CemrlConfig& config, CemrlModel& model)
    : config_(config), model_(model) {}

EvalStats Evaluator::run(int episodes, bool switching, uint64_t seed,
                         const std::function<void(const EvalTick&)>& on_tick) {
  EnvConfig ec = config_.env;
  if (config_.eval.episode_length > 0) ec.episode_length = config_.eval.episode_length;
  ec.trigger = switching ? config_.eval.switching : TriggerConfig{TriggerMode::None};
  Environment env(ec);
  env.setTaskSplit(TaskSplit::Test);
  TaskInference inference(model_.encoder(), model_.normalizer(), env.observationDim(),
                          env.actionDim());
  const int O = env.observationDim(), D = config_.encoder.latent_dim;
  Eigen::MatrixXf obs_z(O + D, 1);
  Eigen::VectorXd action(env.actionDim());
  std::mt19937_64 unused_rng(0);  // deterministic acting draws nothing
  const bool velocity = ec.tasks.family == TaskFamily::GoalVelocity;

  EvalStats stats;
  double total_return = 0, error_sum = 0, settle_sum = 0;
  long error_count = 0;
  int settled = 0;
  for (int e = 0; e < episodes; ++e) {
    const Transition* t = &env.reset(seed + e);
    inference.reset();
    double episode_return = 0;
    // Settling: ticks since the last change, and a short moving average of |v - goal|.
    int since_change = 0;
    bool settled_now = false;
    std::deque<double> recent;
    ++stats.changes;
    double goal = t->task.params[0];
    while (!env.episodeOver()) {
      const Belief& belief = inference.infer();
      obs_z.topRows(O) = t->next_state.cast<float>();
      obs_z.bottomRows(D) = belief.z;
      action = model_.sac().act(obs_z, true, unused_rng).cast<double>();
      t = &env.step(action);
      if (on_tick) on_tick(EvalTick{e, t, &belief});
      episode_return += t->reward;
      if (!t->diverged) {
        inference.observe(t->state.cast<float>(), t->action.cast<float>(),
                          static_cast<float>(t->reward), t->next_state.cast<float>());
      }
      if (!velocity) continue;
      if (t->task.params[0] != goal) {
        goal = t->task.params[0];
        since_change = 0;
        settled_now = false;
        recent.clear();
        ++stats.changes;
      }
      ++since_change;
      const double err = std::abs(t->forward_velocity - goal);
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
      }
    }
    total_return += episode_return;
    ++stats.episodes;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  stats.mean_return = stats.episodes ? total_return / stats.episodes : nan;
  stats.velocity_error = velocity && error_count ? error_sum / error_count : nan;
  stats.settle_ticks = velocity && settled ? settle_sum / settled : nan;
  stats.settled_fraction = velocity && stats.changes ? double(settled) / stats.changes : nan;
  return stats;
}

}  // namespace cemrl
