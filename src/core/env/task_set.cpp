#include "cemrl/env/task_set.h"

namespace cemrl {

TaskSet::TaskSet(const TaskSetConfig& config) {
  if (config.family == TaskFamily::GoalDirection) {
    train_ = {goalDirectionTask(+1.0, 0), goalDirectionTask(-1.0, 1)};
    test_ = train_;
    return;
  }
  std::mt19937_64 rng(config.seed);
  std::uniform_real_distribution<double> velocity(config.low, config.high);
  for (int i = 0; i < config.num_train; ++i) train_.push_back(goalVelocityTask(velocity(rng), i));
  for (int i = 0; i < config.num_test; ++i) test_.push_back(goalVelocityTask(velocity(rng), i));
}

const std::vector<Task>& TaskSet::tasks(TaskSplit split) const {
  return split == TaskSplit::Train ? train_ : test_;
}

const Task& TaskSet::draw(TaskSplit split, std::mt19937_64& rng, int other_than) const {
  const auto& pool = tasks(split);
  const int n = static_cast<int>(pool.size());
  if (other_than < 0 || other_than >= n || n == 1) {
    return pool[std::uniform_int_distribution<int>(0, n - 1)(rng)];
  }
  // Uniform over the n - 1 other tasks.
  int pick = std::uniform_int_distribution<int>(0, n - 2)(rng);
  if (pick >= other_than) ++pick;
  return pool[pick];
}

}  // namespace cemrl
