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

}  // namespace
}  // namespace cemrl
