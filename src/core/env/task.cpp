#include "cemrl/env/task.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cemrl {

std::string toString(TaskFamily family) {
  switch (family) {
    case TaskFamily::GoalVelocity: return "goal_velocity";
    case TaskFamily::GoalDirection: return "goal_direction";
  }
  throw std::logic_error("unhandled TaskFamily");
}

TaskFamily taskFamilyFromString(const std::string& name) {
  if (name == "goal_velocity") return TaskFamily::GoalVelocity;
  if (name == "goal_direction") return TaskFamily::GoalDirection;
  throw std::invalid_argument("unknown task family '" + name +
                              "' (known: goal_velocity, goal_direction)");
}

std::string Task::describe() const {
  std::ostringstream out;
  out << name() << "[";
  for (size_t i = 0; i < params.size(); ++i) out << (i ? ", " : "") << params[i];
  out << "]";
  if (index >= 0) out << " #" << index;
  return out.str();
}

void validateTask(const Task& task) {
  if (task.params.size() != 1) {
    throw std::invalid_argument("task " + task.name() + " takes 1 parameter, got " +
                                std::to_string(task.params.size()));
  }
  const double value = task.params[0];
  if (!std::isfinite(value)) {
    throw std::invalid_argument("task " + task.name() + " parameter is not finite");
  }
  if (task.family == TaskFamily::GoalDirection && value != 1.0 && value != -1.0) {
    throw std::invalid_argument("goal_direction parameter must be +1 or -1, got " +
                                std::to_string(value));
  }
}

Task goalVelocityTask(double velocity, int index) {
  return Task{TaskFamily::GoalVelocity, index, {velocity}};
}

Task goalDirectionTask(double direction, int index) {
  return Task{TaskFamily::GoalDirection, index, {direction}};
}

}  // namespace cemrl
