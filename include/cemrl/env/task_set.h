#pragma once

#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cemrl/env/env_config.h"
#include "cemrl/env/task.h"

namespace cemrl {

enum class TaskSplit { Train, Test };

// The training and test tasks of an environment, a function of the config's seed alone.
// Goal velocities are drawn from U[low, high]; directions are always {+1, -1}.
// With several base tasks (cheetah-mixed-tasks), each split holds the fixed tasks of the
// other families first, in base_tasks order and at the same index in both splits
// (rollover +1, -1; stand-up; directions +1, -1), then num_train / num_test goal
// velocities: the test split has new velocities but the same fixed tasks (paper 6.4).
class TaskSet {
 public:
  // Throws std::invalid_argument for a start_task outside either split.
  explicit TaskSet(const TaskSetConfig& config);

  const std::vector<Task>& tasks(TaskSplit split) const;
  // A task of `split` drawn uniformly; with `other_than` >= 0 never that index
  // (when the split has more than one task), so that a trigger really changes the task.
  // Several base tasks: the base task is drawn uniformly first, then a task inside it,
  // so that one stand-up task is met as often as all goal velocities together.
  const Task& draw(TaskSplit split, std::mt19937_64& rng, int other_than = -1) const;
  // The task every episode starts with (config.start_task), or nullptr: draw one.
  const Task* startTask(TaskSplit split) const;

  // Task `index` of `split`. Throws std::invalid_argument, naming the split's size, for
  // an index it does not have.
  const Task& at(TaskSplit split, int index) const;

  // The parameter range a family was trained on: goal velocities [tasks.low,
  // tasks.high] (m/s), the fixed families the values they take in the set. Commands
  // outside it ask the model for something it has never seen.
  struct Range {
    double low = 0.0;
    double high = 0.0;
  };
  // std::nullopt when the set has no task of `family`.
  std::optional<Range> trainedRange(TaskFamily family) const;
  // Empty when `task`'s parameter lies inside its family's trained range (ends
  // included); otherwise a sentence saying so that states the range.
  std::string outsideTrainedRange(const Task& task) const;

  // Tasks a family contributes without drawing (0 for goal velocities).
  static int fixedTaskCount(TaskFamily family);

 private:
  const Task& drawMixed(const std::vector<Task>& pool, std::mt19937_64& rng,
                        int other_than) const;

  std::vector<Task> train_;
  std::vector<Task> test_;
  int num_base_tasks_ = 1;
  int start_task_ = -1;
  std::vector<TaskFamily> families_;
  double low_ = 0.0, high_ = 0.0;  // goal velocity range (config.low / high)
};

}  // namespace cemrl
