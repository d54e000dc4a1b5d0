#pragma once

#include <string>

#include "cemrl/eigen_core.h"

#include "cemrl/env/task.h"
#include "cemrl/env/transition.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/Task.h"
#include "cemrl_ros/Transition.h"

namespace cemrl_ros {

Task toMsg(const cemrl::Task& task);
// Throws std::invalid_argument for an unknown family or parameters that do not fit it.
// An empty name means `fallback_family`.
cemrl::Task fromMsg(const Task& msg, cemrl::TaskFamily fallback_family);

// Fills `out` (header.stamp and frame_id are the caller's).
void toMsg(const cemrl::Transition& transition, Transition& out);

// Copies a valid action into `out` (size `dim`); otherwise false with a reason.
bool actionFromMsg(const Action& msg, int dim, Eigen::VectorXd& out, std::string& reason);

}  // namespace cemrl_ros
