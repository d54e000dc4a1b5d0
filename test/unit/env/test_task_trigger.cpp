// Task changes inside an episode: by location, by time, never (stationary), by command.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "cemrl/env/environment.h"

namespace cemrl {
namespace {

EnvConfig configWith(TriggerMode mode) {
  EnvConfig c;
  c.episode_length = 1000;
  c.trigger.mode = mode;
  return c;
}

const Eigen::VectorXd kZero = Eigen::VectorXd::Zero(6);

// Moves the torso to x (m) through the physics state, as a test hook.
void placeTorso(Environment& env, double x) {
  env.sim().data()->qpos[env.sim().qposAddress("rootx")] = x;
}

TEST(TaskTrigger, LocationCrossingChangesTheTask) {
  Environment env(configWith(TriggerMode::Location));
  env.reset(7);
  const double landmark = env.trigger().nextPositiveLandmark();
  EXPECT_GE(landmark, 10.0);
  EXPECT_LE(landmark, 15.0);
  EXPECT_LE(env.trigger().nextNegativeLandmark(), -10.0);
  const Task before = env.currentTask();
  placeTorso(env, landmark - 1.0);
  EXPECT_EQ(env.step(kZero).task, before);
  EXPECT_EQ(env.currentTask(), before) << "no landmark passed yet";
  placeTorso(env, landmark + 0.5);
  const Transition& crossing = env.step(kZero);
  EXPECT_EQ(crossing.task, before) << "the crossing step is still rewarded under the old task";
  EXPECT_NE(env.currentTask().index, before.index);
  EXPECT_EQ(env.step(kZero).task, env.currentTask());
  // Landmarks march outward: the next one is 10-15 m further.
  const double next = env.trigger().nextPositiveLandmark();
  EXPECT_GE(next - landmark, 10.0);
  EXPECT_LE(next - landmark, 15.0);
}

TEST(TaskTrigger, NegativeLandmarkToo) {
  Environment env(configWith(TriggerMode::Location));
  env.reset(8);
  const Task before = env.currentTask();
  placeTorso(env, env.trigger().nextNegativeLandmark() - 0.5);
  env.step(kZero);
  EXPECT_NE(env.currentTask().index, before.index);
}

TEST(TaskTrigger, LandmarksAreRedrawnEachEpisode) {
  Environment env(configWith(TriggerMode::Location));
  env.reset(1);
  const double first = env.trigger().nextPositiveLandmark();
  env.reset(2);
  EXPECT_NE(env.trigger().nextPositiveLandmark(), first);
}

TEST(TaskTrigger, DirectionFlipsAtLandmark) {
  EnvConfig c = configWith(TriggerMode::Location);
  c.tasks.family = TaskFamily::GoalDirection;
  Environment env(c);
  env.reset(3, goalDirectionTask(1.0));
  placeTorso(env, env.trigger().nextPositiveLandmark() + 0.1);
  env.step(kZero);
  EXPECT_EQ(env.currentTask().params[0], -1.0);
}

TEST(TaskTrigger, TimeTriggerFiresWithinItsInterval) {
  EnvConfig c = configWith(TriggerMode::Time);
  c.trigger.min_interval_steps = 20;
  c.trigger.max_interval_steps = 40;
  Environment env(c);
  env.reset(11);
  int last_change = 0;
  int changes = 0;
  Task task = env.currentTask();
  for (int k = 1; k <= 400; ++k) {
    env.step(kZero);
    if (!(env.currentTask() == task)) {
      const int interval = k - last_change;
      EXPECT_GE(interval, 20) << "change at step " << k;
      EXPECT_LE(interval, 40) << "change at step " << k;
      last_change = k;
      task = env.currentTask();
      ++changes;
    }
  }
  EXPECT_GE(changes, 400 / 40);
  EXPECT_LE(changes, 400 / 20);
}

TEST(TaskTrigger, StationaryNeverChanges) {
  for (TriggerMode mode : {TriggerMode::None, TriggerMode::Command}) {
    Environment env(configWith(mode));
    env.reset(5);
    const Task task = env.currentTask();
    for (int k = 0; k < 300; ++k) {
      if (k % 50 == 0) placeTorso(env, 20.0 * (k / 50 + 1));  // far past any landmark
      ASSERT_EQ(env.step(kZero).task, task) << toString(mode) << " step " << k;
    }
  }
}

TEST(TaskTrigger, CommandAppliesAtTheNextStep) {
  Environment env(configWith(TriggerMode::None));
  env.reset(5, goalVelocityTask(1.0, 3));
  env.step(kZero);
  env.setTask(goalVelocityTask(2.5));
  EXPECT_EQ(env.lastTransition().task.params[0], 1.0);
  const Transition& t = env.step(kZero);
  EXPECT_EQ(t.task.params[0], 2.5);
  EXPECT_EQ(t.task.index, -1);
  const Eigen::VectorXd a = Eigen::VectorXd::Zero(6);
  EXPECT_NEAR(t.reward, -std::abs(t.forward_velocity - 2.5), 1e-12);
  EXPECT_EQ(env.step(a).task.params[0], 2.5) << "a commanded task stays";
}

TEST(TaskTrigger, CommandBeforeTheFirstStepAppliesToIt) {
  Environment env(configWith(TriggerMode::None));
  env.reset(5);
  env.setTask(goalVelocityTask(0.7));
  EXPECT_EQ(env.step(kZero).task.params[0], 0.7);
}

TEST(TaskTrigger, CommandAfterTheLastStepAppliesToTheNextEpisode) {
  EnvConfig c = configWith(TriggerMode::None);
  c.episode_length = 3;
  Environment env(c);
  env.reset(5);
  while (!env.episodeOver()) env.step(kZero);
  env.setTask(goalVelocityTask(2.25));
  EXPECT_EQ(env.reset(6).task.params[0], 2.25);
  EXPECT_EQ(env.step(kZero).task.params[0], 2.25);
  EXPECT_NE(env.reset(7).task.params[0], 2.25) << "a command applies once";
}

TEST(TaskTrigger, TestSplitDrawsTestTasks) {
  Environment env(configWith(TriggerMode::None));
  env.setTaskSplit(TaskSplit::Test);
  const auto& test = env.taskSet().tasks(TaskSplit::Test);
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const Task task = env.reset(seed).task;
    ASSERT_GE(task.index, 0);
    ASSERT_LT(task.index, static_cast<int>(test.size()));
    EXPECT_EQ(task, test[task.index]);
  }
}

// Live reconfiguration (Environment::setTrigger, what sim_node's dynamic_reconfigure
// calls): the next change follows the new config from where the robot is now.
TEST(TaskTrigger, NewTimeIntervalsCountFromTheStepTheyAreSet) {
  EnvConfig c = configWith(TriggerMode::Time);
  c.trigger.min_interval_steps = c.trigger.max_interval_steps = 500;
  Environment env(c);
  env.reset(3);
  for (int i = 0; i < 10; ++i) env.step(kZero);
  TriggerConfig fast = c.trigger;
  fast.min_interval_steps = fast.max_interval_steps = 4;
  env.setTrigger(fast);
  EXPECT_EQ(env.config().trigger.max_interval_steps, 4);
  EXPECT_EQ(env.trigger().config().max_interval_steps, 4);
  EXPECT_EQ(env.trigger().stepsUntilChange(), 4);
  const Task before = env.currentTask();
  for (int i = 0; i < 3; ++i) env.step(kZero);
  EXPECT_EQ(env.currentTask(), before) << "3 of the new 4 steps";
  env.step(kZero);
  EXPECT_NE(env.currentTask().index, before.index) << "the 4th step changes the task";
  // The next episode draws from the new config too.
  env.reset(4);
  EXPECT_EQ(env.trigger().stepsUntilChange(), 4);
}

TEST(TaskTrigger, NewLandmarksAreOneSpacingFromTheTorso) {
  Environment env(configWith(TriggerMode::Time));
  env.reset(5);
  placeTorso(env, 3.0);
  TriggerConfig location;
  location.mode = TriggerMode::Location;
  location.landmark_spacing = 2.0;
  location.landmark_jitter = 0.0;
  env.setTrigger(location);
  EXPECT_DOUBLE_EQ(env.trigger().nextPositiveLandmark(), 5.0);
  EXPECT_DOUBLE_EQ(env.trigger().nextNegativeLandmark(), 1.0);
  const Task before = env.currentTask();
  placeTorso(env, 5.5);
  env.step(kZero);
  EXPECT_NE(env.currentTask().index, before.index);
}

TEST(TaskTrigger, SwitchedOffNoLongerChangesTheTask) {
  EnvConfig c = configWith(TriggerMode::Time);
  c.trigger.min_interval_steps = c.trigger.max_interval_steps = 2;
  Environment env(c);
  env.reset(6);
  TriggerConfig off = c.trigger;
  off.mode = TriggerMode::None;
  env.setTrigger(off);
  const Task before = env.currentTask();
  for (int i = 0; i < 20; ++i) env.step(kZero);
  EXPECT_EQ(env.currentTask(), before);
}

TEST(TaskTrigger, InvalidConfigIsRefusedAndTheOldOneKept) {
  EnvConfig c = configWith(TriggerMode::Time);
  c.trigger.min_interval_steps = c.trigger.max_interval_steps = 7;
  Environment env(c);
  env.reset(7);
  env.step(kZero);
  TriggerConfig bad = c.trigger;
  bad.min_interval_steps = 50;
  bad.max_interval_steps = 10;
  try {
    env.setTrigger(bad);
    FAIL() << "min_interval_steps > max_interval_steps accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("got 50 and 10"), std::string::npos) << e.what();
  }
  TriggerConfig no_spacing = c.trigger;
  no_spacing.landmark_spacing = 0.0;
  EXPECT_THROW(env.setTrigger(no_spacing), std::invalid_argument);
  EXPECT_EQ(env.config().trigger.min_interval_steps, 7);
  EXPECT_EQ(env.trigger().config().min_interval_steps, 7);
  EXPECT_EQ(env.trigger().stepsUntilChange(), 6) << "the running interval is untouched";
}

TEST(TaskTrigger, DescribeNamesTheModeAndItsNumbers) {
  TriggerConfig c;
  c.mode = TriggerMode::Time;
  EXPECT_EQ(c.describe(), "time, every 100-300 steps");
  c.mode = TriggerMode::Location;
  EXPECT_EQ(c.describe(), "location, every 10 + U[0, 5] m");
  c.mode = TriggerMode::Command;
  EXPECT_EQ(c.describe(), "command");
}

}  // namespace
}  // namespace cemrl
