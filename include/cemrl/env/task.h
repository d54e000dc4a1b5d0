#pragma once

#include <string>
#include <vector>

namespace cemrl {

// What a task asks of the robot. The family (the base task of cheetah-mixed-tasks) fixes
// the reward's shape; the one parameter fixes the task inside the family: goal velocity
// in m/s, direction +1 / -1, rollover direction +1 (forward) / -1 (backward), and 0 for
// stand-up, which has no sub-tasks (the slot keeps every task one parameter, as the
// Task message and the replay buffer's ground truth expect).
enum class TaskFamily { GoalVelocity, GoalDirection, Rollover, StandUp };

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
// (wrong count, non-finite, a direction other than +1 / -1, stand-up other than 0).
void validateTask(const Task& task);

Task goalVelocityTask(double velocity, int index = -1);
Task goalDirectionTask(double direction, int index = -1);
Task rolloverTask(double direction, int index = -1);
Task standUpTask(int index = -1);

}  // namespace cemrl
