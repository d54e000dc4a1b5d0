#include "cemrl/env/task_reward.h"

#include <cmath>
#include <stdexcept>

namespace cemrl {

double taskReward(const Task& task, const StepMeasures& m, double ctrl_cost_weight,
                  double sum_sq_action, double direction_weight) {
  const double ctrl_cost = ctrl_cost_weight * sum_sq_action;
  const double param = task.params[0];
  switch (task.family) {
    case TaskFamily::GoalVelocity: return -std::abs(m.forward_velocity - param) - ctrl_cost;
    case TaskFamily::GoalDirection:
      // A weight of 1 (the default) leaves param * velocity bit for bit as it was.
      return direction_weight * param * m.forward_velocity - ctrl_cost;
    case TaskFamily::Rollover: return param * m.pitch_velocity - ctrl_cost;
    case TaskFamily::StandUp: return m.height - ctrl_cost;
  }
  throw std::logic_error("unhandled TaskFamily");
}

}  // namespace cemrl
