// The Task message carries the base task by name: the mixed-tasks families go through
// it unchanged (no new fields), and unknown names are refused.
#include <gtest/gtest.h>

#include <stdexcept>

#include "cemrl_ros/msg_conversions.h"

namespace {

TEST(TaskMsgConversion, NewBaseTasksRoundTrip) {
  for (const cemrl::Task& task : {cemrl::rolloverTask(1.0, 0), cemrl::rolloverTask(-1.0, 1),
                                  cemrl::standUpTask(2), cemrl::goalVelocityTask(1.5, 7)}) {
    const cemrl_ros::Task msg = cemrl_ros::toMsg(task);
    EXPECT_EQ(msg.name, task.name());
    const cemrl::Task back = cemrl_ros::fromMsg(msg, cemrl::TaskFamily::GoalVelocity);
    EXPECT_EQ(back.family, task.family);
    EXPECT_EQ(back.params, task.params);
    EXPECT_EQ(back.index, -1) << "a task from a message is a command";
  }
  cemrl::Transition t;
  t.state = t.next_state = Eigen::VectorXd::Zero(3);
  t.action = Eigen::VectorXd::Zero(2);
  t.task = cemrl::standUpTask(2);
  cemrl_ros::Transition out;
  cemrl_ros::toMsg(t, out);
  EXPECT_EQ(out.task.name, "stand_up");
}

TEST(TaskMsgConversion, BadTasksAreRefused) {
  cemrl_ros::Task msg;
  msg.name = "backflip";
  msg.params = {1.0};
  EXPECT_THROW(cemrl_ros::fromMsg(msg, cemrl::TaskFamily::GoalVelocity), std::invalid_argument);
  msg.name = "rollover";
  msg.params = {0.5};
  EXPECT_THROW(cemrl_ros::fromMsg(msg, cemrl::TaskFamily::GoalVelocity), std::invalid_argument);
  msg.name = "stand_up";
  msg.params = {};
  EXPECT_THROW(cemrl_ros::fromMsg(msg, cemrl::TaskFamily::GoalVelocity), std::invalid_argument);
}

}  // namespace
