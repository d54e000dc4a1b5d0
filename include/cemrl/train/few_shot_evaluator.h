#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "cemrl/eigen_core.h"

#include "cemrl/env/transition.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/model/task_inference.h"

namespace cemrl {

struct FewShotStats {
  int tasks = 0;
  int episodes_per_task = 0;
  // Mean return over the test tasks of the n-th episode on each task (n = 0, 1, ...).
  std::vector<double> mean_return_by_episode;
  // The reported number: the last episode's mean return (PEARL's protocol).
  double final_return = 0.0;
  // Velocity tasks: mean |v - v_goal| over the last episode (NaN otherwise).
  double final_velocity_error = 0.0;
};

// The posterior one few-shot episode acts on, before that episode runs.
struct FewShotEpisode {
  int task = 0;     // test task number, 0..tasks-1
  int episode = 0;  // on that task, 0..episodes_per_task-1
  const Belief* belief = nullptr;
  // Raw (unnormalised) context features (featureDim x T) and mask (T x 1) it came from.
  const Eigen::MatrixXf* context = nullptr;
  const Eigen::MatrixXf* mask = nullptr;
};

struct FewShotTick {
  int task = 0;
  int episode = 0;
  const Transition* transition = nullptr;
  const Eigen::VectorXf* policy_z = nullptr;  // the z the action was chosen on
};

// PEARL's few-shot evaluation protocol (PEARL mode): on each test task, episodes run in
// sequence with the deterministic policy; the posterior of episode n is computed once,
// before it starts, from a context of T transitions drawn uniformly from episodes
// 1..n-1 of that task (episode 1 acts on the prior), and the return of the last episode
// is reported. PEARL fuses every accumulated transition at test time; we draw T of them,
// the set size the encoder was trained on, so that the posterior's width at test time
// matches training. z is the posterior mean (CEMRL's choice), not a sample.
class FewShotEvaluator {
 public:
  FewShotEvaluator(const CemrlConfig& config, CemrlModel& model);

  // `tasks` test tasks, `episodes_per_task` episodes each (>= 1). The task of test task
  // j is drawn by the reset with seed + j * episodes_per_task; its episode n resets with
  // seed + j * episodes_per_task + n, and the context draws come from a stream of seed
  // and j. The same model, seed and counts give the same numbers.
  FewShotStats run(int tasks, int episodes_per_task, uint64_t seed,
                   const std::function<void(const FewShotEpisode&)>& on_episode = nullptr,
                   const std::function<void(const FewShotTick&)>& on_tick = nullptr);

 private:
  CemrlConfig config_;
  CemrlModel& model_;
};

}  // namespace cemrl
