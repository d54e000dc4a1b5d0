#pragma once

#include <string>

#include "cemrl/eigen_core.h"

#include "cemrl/env/task.h"
#include "cemrl/env/task_set.h"
#include "cemrl/env/transition.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/Task.h"
#include "cemrl_ros/Transition.h"

namespace cemrl_ros {

Task toMsg(const cemrl::Task& task);
// Throws std::invalid_argument for an unknown family or parameters that do not fit it.
// An empty name means `fallback_family`.
cemrl::Task fromMsg(const Task& msg, cemrl::TaskFamily fallback_family);

// A task as ~set_task and ~reset_episode read it (SetTask.srv):
// - params empty, index >= 0: task `index` of `split` of `set` (with its index); a
//   name, if given, must be that task's family;
// - params given: a commanded task (index -1) of the named family (empty name:
//   `fallback_family`); the index must be -1 or left at the message's default 0, so that
//   a request naming both cannot silently drop one of them;
// - a commanded parameter outside the set's trained range is refused unless
//   `out_of_range_ok`; `warning` then says that it is outside.
// Throws std::invalid_argument with a message for the caller to return otherwise. The
// family's fit to the environment is Environment::checkTaskFits'.
struct CommandedTask {
  cemrl::Task task;
  std::string warning;  // empty: inside the trained range
};
CommandedTask taskFromCommand(const Task& msg, const cemrl::TaskSet& set,
                              cemrl::TaskSplit split, cemrl::TaskFamily fallback_family,
                              bool out_of_range_ok);

// Fills `out` (header.stamp and frame_id are the caller's).
void toMsg(const cemrl::Transition& transition, Transition& out);

// Copies a valid action into `out` (size `dim`); otherwise false with a reason.
bool actionFromMsg(const Action& msg, int dim, Eigen::VectorXd& out, std::string& reason);

}  // namespace cemrl_ros
