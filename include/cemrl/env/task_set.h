#pragma once

#include <random>
#include <vector>

#include "cemrl/env/env_config.h"
#include "cemrl/env/task.h"

namespace cemrl {

enum class TaskSplit { Train, Test };

// The training and test tasks of an environment, a function of the config's seed alone.
// Goal velocities are drawn from U[low, high]; directions are always {+1, -1}.
class TaskSet {
 public:
  explicit TaskSet(const TaskSetConfig& config);

  const std::vector<Task>& tasks(TaskSplit split) const;
  // A task of `split` drawn uniformly; with `other_than` >= 0 never that index
  // (when the split has more than one task), so that a trigger really changes the task.
  const Task& draw(TaskSplit split, std::mt19937_64& rng, int other_than = -1) const;

 private:
  std::vector<Task> train_;
  std::vector<Task> test_;
};

}  // namespace cemrl
