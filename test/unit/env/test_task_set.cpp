#include <gtest/gtest.h>

#include "cemrl/env/task_set.h"

namespace cemrl {
namespace {

TEST(TaskSet, VelocitiesFromTheSeedWithinRange) {
  TaskSetConfig c;
  c.low = 0.5;
  c.high = 3.0;
  c.num_train = 100;
  c.num_test = 30;
  c.seed = 4;
  const TaskSet a(c), b(c);
  ASSERT_EQ(a.tasks(TaskSplit::Train).size(), 100u);
  ASSERT_EQ(a.tasks(TaskSplit::Test).size(), 30u);
  EXPECT_EQ(a.tasks(TaskSplit::Train), b.tasks(TaskSplit::Train));
  EXPECT_EQ(a.tasks(TaskSplit::Test), b.tasks(TaskSplit::Test));
  for (const auto& t : a.tasks(TaskSplit::Train)) {
    EXPECT_GE(t.params[0], 0.5);
    EXPECT_LE(t.params[0], 3.0);
  }
  c.seed = 5;
  EXPECT_NE(TaskSet(c).tasks(TaskSplit::Train), a.tasks(TaskSplit::Train));
}

TEST(TaskSet, DirectionsArePlusAndMinusOne) {
  TaskSetConfig c;
  c.family = TaskFamily::GoalDirection;
  const TaskSet set(c);
  ASSERT_EQ(set.tasks(TaskSplit::Train).size(), 2u);
  EXPECT_EQ(set.tasks(TaskSplit::Train)[0].params[0], 1.0);
  EXPECT_EQ(set.tasks(TaskSplit::Train)[1].params[0], -1.0);
}

TEST(TaskSet, DrawAvoidsTheCurrentTask) {
  TaskSetConfig c;
  c.num_train = 3;
  const TaskSet set(c);
  std::mt19937_64 rng(1);
  for (int k = 0; k < 100; ++k) EXPECT_NE(set.draw(TaskSplit::Train, rng, 1).index, 1);
}

TEST(TaskSet, TaskNamesRoundTrip) {
  for (TaskFamily f : {TaskFamily::GoalVelocity, TaskFamily::GoalDirection}) {
    EXPECT_EQ(taskFamilyFromString(toString(f)), f);
  }
  EXPECT_THROW(taskFamilyFromString("goal_speed"), std::invalid_argument);
  EXPECT_THROW(validateTask(goalDirectionTask(0.3)), std::invalid_argument);
}

// Commands are checked against what the model was trained on: the goal velocity range
// with both ends included, nothing of a family the set does not have.
TEST(TaskSet, TrainedRangeOfGoalVelocities) {
  TaskSetConfig c;
  c.low = 0.5;
  c.high = 3.0;
  const TaskSet set(c);
  const auto range = set.trainedRange(TaskFamily::GoalVelocity);
  ASSERT_TRUE(range);
  EXPECT_EQ(range->low, 0.5);
  EXPECT_EQ(range->high, 3.0);
  EXPECT_FALSE(set.trainedRange(TaskFamily::GoalDirection));
  for (double inside : {0.5, 1.75, 3.0}) {
    EXPECT_EQ(set.outsideTrainedRange(goalVelocityTask(inside)), "") << inside;
  }
  for (double outside : {0.4999, 3.0001, -1.0, 1e9}) {
    const std::string why = set.outsideTrainedRange(goalVelocityTask(outside));
    EXPECT_NE(why.find("outside the trained range"), std::string::npos) << why;
    EXPECT_NE(why.find("0.5 to 3 m/s"), std::string::npos) << why;
  }
  const std::string other = set.outsideTrainedRange(goalDirectionTask(1.0));
  EXPECT_NE(other.find("no goal_direction tasks"), std::string::npos) << other;
  // Every task of the set lies inside its own range.
  for (const Task& t : set.tasks(TaskSplit::Test)) EXPECT_EQ(set.outsideTrainedRange(t), "");
}

TEST(TaskSet, TrainedRangeOfMixedTasks) {
  TaskSetConfig c;
  c.base_tasks = {TaskFamily::GoalVelocity, TaskFamily::Rollover, TaskFamily::StandUp};
  c.low = 1.0;
  c.high = 2.0;
  c.num_train = 4;
  c.num_test = 2;
  const TaskSet set(c);
  const auto rollover = set.trainedRange(TaskFamily::Rollover);
  ASSERT_TRUE(rollover);
  EXPECT_EQ(rollover->low, -1.0);
  EXPECT_EQ(rollover->high, 1.0);
  const auto stand = set.trainedRange(TaskFamily::StandUp);
  ASSERT_TRUE(stand);
  EXPECT_EQ(stand->low, 0.0);
  EXPECT_EQ(stand->high, 0.0);
  EXPECT_EQ(set.outsideTrainedRange(rolloverTask(-1.0)), "");
  EXPECT_EQ(set.outsideTrainedRange(standUpTask()), "");
  EXPECT_NE(set.outsideTrainedRange(goalVelocityTask(2.5)), "");
  EXPECT_NE(set.outsideTrainedRange(goalDirectionTask(1.0)), "");
}

TEST(TaskSet, AtRefusesIndicesItDoesNotHave) {
  TaskSetConfig c;
  c.num_train = 5;
  c.num_test = 3;
  const TaskSet set(c);
  EXPECT_EQ(set.at(TaskSplit::Train, 4), set.tasks(TaskSplit::Train)[4]);
  EXPECT_EQ(set.at(TaskSplit::Test, 2).index, 2);
  EXPECT_THROW(set.at(TaskSplit::Test, 3), std::invalid_argument);
  EXPECT_THROW(set.at(TaskSplit::Train, -1), std::invalid_argument);
  try {
    set.at(TaskSplit::Train, 999999);
    ADD_FAILURE() << "index 999999 was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("train task set has 5 tasks, 0 to 4"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cemrl
