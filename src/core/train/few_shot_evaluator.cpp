#include "cemrl/train/few_shot_evaluator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cemrl/data/transition_features.h"
#include "cemrl/env/environment.h"

namespace cemrl {

FewShotEvaluator::FewShotEvaluator(const CemrlConfig& config, CemrlModel& model)
    : config_(config), model_(model) {
  if (config.encoder.num_classes != 1) {
    throw std::invalid_argument(
        "FewShotEvaluator: the few-shot protocol is for the "
        "single-Gaussian (K = 1) PEARL mode, got K = " +
        std::to_string(config.encoder.num_classes));
  }
}

FewShotStats FewShotEvaluator::run(int tasks, int episodes_per_task, uint64_t seed,
                                   const std::function<void(const FewShotEpisode&)>& on_episode,
                                   const std::function<void(const FewShotTick&)>& on_tick) {
  if (tasks < 0 || episodes_per_task < 1) {
    throw std::invalid_argument("FewShotEvaluator::run: tasks >= 0 and episodes_per_task >= 1");
  }
  EnvConfig ec = config_.env;
  if (config_.eval.episode_length > 0) ec.episode_length = config_.eval.episode_length;
  ec.trigger = TriggerConfig{TriggerMode::None};  // the protocol assumes a fixed task
  Environment env(ec);
  env.setTaskSplit(TaskSplit::Test);
  const int O = env.observationDim(), A = env.actionDim(), D = config_.encoder.latent_dim;
  const int T = config_.encoder.context_length;
  const TransitionFeatures layout{O, A};
  const int F = layout.dim();
  GmmEncoder<float>& encoder = model_.encoder();
  Eigen::MatrixXf obs_z(O + D, 1);
  Eigen::VectorXd action(A);
  std::mt19937_64 unused_rng(0);  // deterministic acting draws nothing
  const bool velocity = ec.tasks.includes(TaskFamily::GoalVelocity);
  Eigen::MatrixXf context(F, T), mask(T, 1), normalised;
  std::vector<Eigen::VectorXf> history;  // earlier episodes of the current task
  std::vector<Eigen::VectorXf> current;
  Belief belief;

  FewShotStats stats;
  stats.tasks = tasks;
  stats.episodes_per_task = episodes_per_task;
  stats.mean_return_by_episode.assign(episodes_per_task, 0.0);
  double error_sum = 0;
  long error_count = 0;
  for (int j = 0; j < tasks; ++j) {
    const uint64_t first = seed + static_cast<uint64_t>(j) * episodes_per_task;
    std::seed_seq seq{seed, static_cast<uint64_t>(j), uint64_t{0xfe45407}};
    std::mt19937_64 context_rng(seq);
    history.clear();
    Task task;
    for (int n = 0; n < episodes_per_task; ++n) {
      const Transition* t = n == 0 ? &env.reset(first) : &env.reset(first + n, task);
      if (n == 0) task = env.currentTask();
      // The posterior for this episode, from earlier episodes only.
      context.setZero();
      mask.setZero();
      if (!history.empty()) {
        std::uniform_int_distribution<size_t> pick(0, history.size() - 1);
        for (int k = 0; k < T; ++k) context.col(k) = history[pick(context_rng)];
        mask.setOnes();
      }
      normalised = context;
      model_.normalizer().applyMasked(normalised, mask);
      encoder.forward(normalised, mask);
      readBelief(encoder, 0, history.empty() ? 0 : T, belief);
      if (on_episode) on_episode(FewShotEpisode{j, n, &belief, &context, &mask});

      current.clear();
      double episode_return = 0;
      while (!env.episodeOver()) {
        obs_z.topRows(O) = t->next_state.cast<float>();
        obs_z.bottomRows(D) = belief.z;
        action = model_.sac().act(obs_z, true, unused_rng).cast<double>();
        t = &env.step(action);
        if (on_tick) on_tick(FewShotTick{j, n, t, &belief.z});
        episode_return += t->reward;
        if (velocity && n + 1 == episodes_per_task) {
          error_sum += std::abs(t->forward_velocity - t->task.params[0]);
          ++error_count;
        }
        if (t->diverged) continue;  // not a real successor: never context
        Eigen::VectorXf f(F);
        layout.write(f, t->state.cast<float>(), t->action.cast<float>(),
                     static_cast<float>(t->reward), t->next_state.cast<float>());
        current.push_back(std::move(f));
      }
      // Only now does this episode become context, for the episodes after it.
      history.insert(history.end(), current.begin(), current.end());
      stats.mean_return_by_episode[n] += episode_return;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double& r : stats.mean_return_by_episode) r = tasks ? r / tasks : nan;
  stats.final_return = stats.mean_return_by_episode.back();
  stats.final_velocity_error = velocity && error_count ? error_sum / error_count : nan;
  return stats;
}

}  // namespace cemrl
