#include "cemrl/env/task_set.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace cemrl {

namespace {
// The tasks of a family that has no drawn parameter, indexed from `first`.
std::vector<Task> fixedTasks(TaskFamily family, int first) {
  switch (family) {
    case TaskFamily::GoalVelocity: return {};
    case TaskFamily::GoalDirection:
      return {goalDirectionTask(+1.0, first), goalDirectionTask(-1.0, first + 1)};
    case TaskFamily::Rollover: return {rolloverTask(+1.0, first), rolloverTask(-1.0, first + 1)};
    case TaskFamily::StandUp: return {standUpTask(first)};
  }
  throw std::logic_error("unhandled TaskFamily");
}
}  // namespace

int TaskSet::fixedTaskCount(TaskFamily family) {
  return static_cast<int>(fixedTasks(family, 0).size());
}

TaskSet::TaskSet(const TaskSetConfig& config)
    : num_base_tasks_(static_cast<int>(config.baseTasks().size())),
      start_task_(config.start_task) {
  if (!config.mixed() && config.family == TaskFamily::GoalDirection) {
    train_ = {goalDirectionTask(+1.0, 0), goalDirectionTask(-1.0, 1)};
    test_ = train_;
  } else if (!config.mixed() && config.family == TaskFamily::GoalVelocity) {
    std::mt19937_64 rng(config.seed);
    std::uniform_real_distribution<double> velocity(config.low, config.high);
    for (int i = 0; i < config.num_train; ++i) {
      train_.push_back(goalVelocityTask(velocity(rng), i));
    }
    for (int i = 0; i < config.num_test; ++i) test_.push_back(goalVelocityTask(velocity(rng), i));
  } else {
    for (TaskFamily f : config.baseTasks()) {
      for (const Task& t : fixedTasks(f, static_cast<int>(train_.size()))) train_.push_back(t);
    }
    test_ = train_;
    if (config.includes(TaskFamily::GoalVelocity)) {
      // Drawn as in a goal-velocity set: the same seed gives the same velocities.
      std::mt19937_64 rng(config.seed);
      std::uniform_real_distribution<double> velocity(config.low, config.high);
      const int fixed = static_cast<int>(train_.size());
      for (int i = 0; i < config.num_train; ++i) {
        train_.push_back(goalVelocityTask(velocity(rng), fixed + i));
      }
      for (int i = 0; i < config.num_test; ++i) {
        test_.push_back(goalVelocityTask(velocity(rng), fixed + i));
      }
    }
  }
  const int smaller = static_cast<int>(std::min(train_.size(), test_.size()));
  if (start_task_ >= smaller) {
    throw std::invalid_argument("config env.tasks.start_task " + std::to_string(start_task_) +
                                " is not a task of both splits (they have " +
                                std::to_string(train_.size()) + " and " +
                                std::to_string(test_.size()) + " tasks)");
  }
}

const std::vector<Task>& TaskSet::tasks(TaskSplit split) const {
  return split == TaskSplit::Train ? train_ : test_;
}

const Task* TaskSet::startTask(TaskSplit split) const {
  return start_task_ >= 0 ? &tasks(split)[start_task_] : nullptr;
}

const Task& TaskSet::draw(TaskSplit split, std::mt19937_64& rng, int other_than) const {
  const auto& pool = tasks(split);
  if (num_base_tasks_ > 1) return drawMixed(pool, rng, other_than);
  const int n = static_cast<int>(pool.size());
  if (other_than < 0 || other_than >= n || n == 1) {
    return pool[std::uniform_int_distribution<int>(0, n - 1)(rng)];
  }
  // Uniform over the n - 1 other tasks.
  int pick = std::uniform_int_distribution<int>(0, n - 2)(rng);
  if (pick >= other_than) ++pick;
  return pool[pick];
}

const Task& TaskSet::drawMixed(const std::vector<Task>& pool, std::mt19937_64& rng,
                               int other_than) const {
  // Weight 1 / (tasks of its family) per task: uniform over base tasks, then inside one.
  std::vector<double> weights(pool.size());
  for (size_t i = 0; i < pool.size(); ++i) {
    int same = 0;
    for (const Task& t : pool) same += t.family == pool[i].family;
    weights[i] = 1.0 / same;
  }
  if (other_than >= 0 && other_than < static_cast<int>(pool.size())) weights[other_than] = 0.0;
  return pool[std::discrete_distribution<size_t>(weights.begin(), weights.end())(rng)];
}

}  // namespace cemrl
