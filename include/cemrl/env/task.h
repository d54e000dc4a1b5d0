#pragma once

#include <string>
#include <vector>

namespace cemrl {

// What a task asks of the robot. The family fixes the reward's shape; the parameters
// fix the task inside the family (goal velocity in m/s, or direction +1 / -1).
enum class TaskFamily { GoalVelocity, GoalDirection };

std::string toString(TaskFamily family);
// Throws std::invalid_argument naming the known families.
TaskFamily taskFamilyFromString(const std::string& name);

struct Task {
  TaskFamily family = TaskFamily::GoalVelocity;
  // Position in the task set it was drawn from; -1 for a task given by command.
  int index = -1;
  std::vector<double> params;

  std::string name() const { return toString(family); }
  std::string describe() const;
  bool operator==(const Task& other) const {
    return family == other.family && index == other.index && params == other.params;
  }
};

// Throws std::invalid_argument when the parameters do not fit the family
// (wrong count, non-finite, a direction other than +1 / -1).
void validateTask(const Task& task);

Task goalVelocityTask(double velocity, int index = -1);
Task goalDirectionTask(double direction, int index = -1);

}  // namespace cemrl
