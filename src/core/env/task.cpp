#include "cemrl/env/task.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cemrl {

std::string toString(TaskFamily family) {
  switch (family) {
    case TaskFamily::GoalVelocity: return "goal_velocity";
    case TaskFamily::GoalDirection: return "goal_direction";
    case TaskFamily::Rollover: return "rollover";
    case TaskFamily::StandUp: return "stand_up";
  }
  throw std::logic_error("unhandled TaskFamily");
}

TaskFamily taskFamilyFromString(const std::string& name) {
  if (name == "goal_velocity") return TaskFamily::GoalVelocity;
  if (name == "goal_direction") return TaskFamily::GoalDirection;
  if (name == "rollover") return TaskFamily::Rollover;
  if (name == "stand_up") return TaskFamily::StandUp;
  throw std::invalid_argument("unknown task family '" + name +
                              "' (known: goal_velocity, goal_direction, rollover, stand_up)");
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
  const bool signed_unit = task.family == TaskFamily::GoalDirection ||
                           task.family == TaskFamily::Rollover;
  if (signed_unit && value != 1.0 && value != -1.0) {
    throw std::invalid_argument(task.name() + " parameter must be +1 or -1, got " +
                                std::to_string(value));
  }
  if (task.family == TaskFamily::StandUp && value != 0.0) {
    throw std::invalid_argument("stand_up has no sub-tasks: its parameter must be 0, got " +
                                std::to_string(value));
  }
}

Task goalVelocityTask(double velocity, int index) {
  return Task{TaskFamily::GoalVelocity, index, {velocity}};
}

Task goalDirectionTask(double direction, int index) {
  return Task{TaskFamily::GoalDirection, index, {direction}};
}

Task rolloverTask(double direction, int index) {
  return Task{TaskFamily::Rollover, index, {direction}};
}

Task standUpTask(int index) { return Task{TaskFamily::StandUp, index, {0.0}}; }

}  // namespace cemrl
