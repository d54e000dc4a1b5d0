// The Task message carries the base task by name: the mixed-tasks families go through
// it unchanged (no new fields), and unknown names are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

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

// ~set_task / ~reset_episode requests (SetTask.srv): by index into the task set, or by
// parameters checked against the trained range.
class TaskFromCommand : public testing::Test {
 protected:
  TaskFromCommand() : set_(config()) {}
  static cemrl::TaskSetConfig config() {
    cemrl::TaskSetConfig c;
    c.low = 0.5;
    c.high = 3.0;
    c.num_train = 6;
    c.num_test = 4;
    return c;
  }
  cemrl_ros::CommandedTask command(const std::string& name, std::vector<double> params,
                                   int index, bool out_of_range_ok = false) const {
    cemrl_ros::Task msg;
    msg.name = name;
    msg.params = std::move(params);
    msg.index = index;
    return cemrl_ros::taskFromCommand(msg, set_, cemrl::TaskSplit::Test,
                                      cemrl::TaskFamily::GoalVelocity, out_of_range_ok);
  }
  static std::string refusal(const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  cemrl::TaskSet set_;
};

TEST_F(TaskFromCommand, ParamsInsideTheRangeAreACommandedTask) {
  for (int index : {-1, 0}) {  // 0: the message's default, the field left out
    const auto c = command("goal_velocity", {2.5}, index);
    EXPECT_EQ(c.task.family, cemrl::TaskFamily::GoalVelocity);
    EXPECT_EQ(c.task.params, std::vector<double>{2.5});
    EXPECT_EQ(c.task.index, -1);
    EXPECT_EQ(c.warning, "");
  }
  EXPECT_EQ(command("", {0.5}, -1).task.params, std::vector<double>{0.5});
  EXPECT_EQ(command("", {3.0}, -1).task.params, std::vector<double>{3.0});
}

TEST_F(TaskFromCommand, OutsideTheRangeOnlyWhenMeant) {
  const std::string why = refusal([&] { command("goal_velocity", {1e9}, -1); });
  EXPECT_NE(why.find("outside the trained range"), std::string::npos) << why;
  EXPECT_NE(why.find("0.5 to 3 m/s"), std::string::npos) << why;
  EXPECT_NE(why.find("out_of_range_ok"), std::string::npos) << why;
  EXPECT_NE(refusal([&] { command("", {0.49}, 0); }), "");
  const auto meant = command("goal_velocity", {4.0}, -1, true);
  EXPECT_EQ(meant.task.params, std::vector<double>{4.0});
  EXPECT_NE(meant.warning.find("0.5 to 3 m/s"), std::string::npos) << meant.warning;
  // The flag does not let through what is no task at all.
  EXPECT_NE(refusal([&] { command("goal_velocity", {std::nan("")}, -1, true); }), "");
}

TEST_F(TaskFromCommand, AnIndexNamesATaskOfTheSet) {
  const auto c = command("", {}, 3);
  EXPECT_EQ(c.task, set_.tasks(cemrl::TaskSplit::Test)[3]);
  EXPECT_EQ(c.task.index, 3);
  EXPECT_EQ(command("goal_velocity", {}, 0).task, set_.tasks(cemrl::TaskSplit::Test)[0]);
  const std::string missing = refusal([&] { command("", {}, 999999); });
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
  EXPECT_NE(missing.find("test task set has 4 tasks"), std::string::npos) << missing;
  EXPECT_NE(refusal([&] { command("", {}, 4); }), "") << "one past the test split";
  EXPECT_NE(refusal([&] { command("", {}, -2); }), "");
  EXPECT_NE(refusal([&] { command("goal_velocity", {2.0}, 2); }), "") << "index and params";
  EXPECT_NE(refusal([&] { command("rollover", {}, 1); }), "") << "task 1 is a goal velocity";
  EXPECT_NE(refusal([&] { command("goal_velocity", {}, -1); }), "") << "neither index nor params";
}

}  // namespace
