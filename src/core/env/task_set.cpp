#include "cemrl/env/task_set.h"

#include <algorithm>
#include <sstream>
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
      start_task_(config.start_task),
      families_(config.baseTasks()),
      low_(config.low),
      high_(config.high) {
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

const Task& TaskSet::at(TaskSplit split, int index) const {
  const auto& pool = tasks(split);
  if (index < 0 || index >= static_cast<int>(pool.size())) {
    throw std::invalid_argument(
        "task index " + std::to_string(index) + " does not exist: the " +
        (split == TaskSplit::Train ? "train" : "test") + " task set has " +
        std::to_string(pool.size()) + " tasks, 0 to " + std::to_string(pool.size() - 1));
  }
  return pool[index];
}

std::optional<TaskSet::Range> TaskSet::trainedRange(TaskFamily family) const {
  if (std::find(families_.begin(), families_.end(), family) == families_.end()) {
    return std::nullopt;
  }
  if (family == TaskFamily::GoalVelocity) return Range{low_, high_};
  // The fixed families' values are the same in both splits.
  std::optional<Range> range;
  for (const Task& t : train_) {
    if (t.family != family) continue;
    if (!range) range = Range{t.params[0], t.params[0]};
    range->low = std::min(range->low, t.params[0]);
    range->high = std::max(range->high, t.params[0]);
  }
  return range;
}

std::string TaskSet::outsideTrainedRange(const Task& task) const {
  const std::optional<Range> range = trainedRange(task.family);
  if (!range) {
    std::string families;
    for (TaskFamily f : families_) families += (families.empty() ? "" : ", ") + toString(f);
    return "the task set has no " + task.name() + " tasks (it has " + families + ")";
  }
  if (task.params.size() == 1 && task.params[0] >= range->low && task.params[0] <= range->high) {
    return "";
  }
  std::ostringstream out;
  out << "task " << task.describe() << " lies outside the trained range of " << task.name()
      << ", " << range->low << " to " << range->high;
  if (task.family == TaskFamily::GoalVelocity) out << " m/s (env.tasks.low, env.tasks.high)";
  return out.str();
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
