#include "cemrl_ros/msg_conversions.h"

#include <cmath>
#include <stdexcept>

namespace cemrl_ros {

namespace {
void copyVector(const Eigen::VectorXd& in, std::vector<double>& out) {
  out.assign(in.data(), in.data() + in.size());
}
}  // namespace

Task toMsg(const cemrl::Task& task) {
  Task msg;
  msg.name = task.name();
  msg.index = task.index;
  msg.params = task.params;
  return msg;
}

cemrl::Task fromMsg(const Task& msg, cemrl::TaskFamily fallback_family) {
  cemrl::Task task;
  task.family = msg.name.empty() ? fallback_family : cemrl::taskFamilyFromString(msg.name);
  task.index = -1;  // a task that arrives by message is a command, whatever it says
  task.params = msg.params;
  cemrl::validateTask(task);
  return task;
}

CommandedTask taskFromCommand(const Task& msg, const cemrl::TaskSet& set,
                              cemrl::TaskSplit split, cemrl::TaskFamily fallback_family,
                              bool out_of_range_ok) {
  if (msg.index < -1) {
    throw std::invalid_argument("task index " + std::to_string(msg.index) +
                                " is neither a task set index (>= 0) nor -1 (a commanded task)");
  }
  CommandedTask out;
  if (msg.params.empty() && msg.index >= 0) {
    out.task = set.at(split, msg.index);
    if (!msg.name.empty() && cemrl::taskFamilyFromString(msg.name) != out.task.family) {
      throw std::invalid_argument("task index " + std::to_string(msg.index) + " is " +
                                  out.task.describe() + ", not a " + msg.name + " task");
    }
    return out;
  }
  if (msg.index > 0) {
    throw std::invalid_argument(
        "task index " + std::to_string(msg.index) +
        " given with params: give either an index into the task set (params empty) or "
        "params (index -1), not both");
  }
  out.task = fromMsg(msg, fallback_family);
  const std::string outside = set.outsideTrainedRange(out.task);
  if (!outside.empty()) {
    if (!out_of_range_ok) {
      throw std::invalid_argument(outside + "; set out_of_range_ok to command it anyway");
    }
    out.warning = outside + " (out_of_range_ok)";
  }
  return out;
}

void toMsg(const cemrl::Transition& t, Transition& out) {
  out.episode = static_cast<uint32_t>(t.episode);
  out.step = static_cast<uint32_t>(t.step);
  out.reset = t.reset;
  copyVector(t.state, out.state);
  copyVector(t.action, out.action);
  out.reward = t.reward;
  copyVector(t.next_state, out.next_state);
  out.done = t.done;
  out.truncated = t.truncated;
  out.diverged = t.diverged;
  out.task = toMsg(t.task);
  out.forward_velocity = t.forward_velocity;
}

bool actionFromMsg(const Action& msg, int dim, Eigen::VectorXd& out, std::string& reason) {
  if (static_cast<int>(msg.action.size()) != dim) {
    reason = "action has " + std::to_string(msg.action.size()) + " entries, expected " +
             std::to_string(dim);
    return false;
  }
  for (double a : msg.action) {
    if (!std::isfinite(a)) {
      reason = "action has NaN or inf entries";
      return false;
    }
  }
  out = Eigen::Map<const Eigen::VectorXd>(msg.action.data(), dim);
  return true;
}

}  // namespace cemrl_ros
