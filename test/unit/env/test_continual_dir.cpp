// cheetah-continual-dir (paper section 6.3): every episode starts running forward; the
// backward task is reachable only through the landmark ahead, so the robot has to learn
// the first direction before it meets the second.
#include <gtest/gtest.h>

#include "cemrl/env/environment.h"
#include "cemrl/config/cemrl_config.h"

namespace cemrl {
namespace {

const Eigen::VectorXd kZero = Eigen::VectorXd::Zero(6);

EnvConfig continualConfig() {
  return CemrlConfig::fromFile(packageDir() + "/config/cheetah_continual_dir.yaml").env;
}

void placeTorso(Environment& env, double x) {
  env.sim().data()->qpos[env.sim().qposAddress("rootx")] = x;
}

TEST(ContinualDir, ShippedConfig) {
  const CemrlConfig c = CemrlConfig::fromFile(packageDir() + "/config/cheetah_continual_dir.yaml");
  EXPECT_EQ(c.env.tasks.family, TaskFamily::GoalDirection);
  EXPECT_EQ(c.env.tasks.start_task, 0);
  EXPECT_EQ(c.env.trigger.mode, TriggerMode::Location);
  EXPECT_EQ(c.env.trigger.first_landmark, LandmarkSide::Positive);
  EXPECT_EQ(c.encoder.num_classes, 2);
}

TEST(ContinualDir, EveryEpisodeStartsForward) {
  Environment env(continualConfig());
  for (TaskSplit split : {TaskSplit::Train, TaskSplit::Test}) {
    env.setTaskSplit(split);
    for (uint64_t seed = 0; seed < 50; ++seed) {
      ASSERT_EQ(env.reset(seed).task, goalDirectionTask(1.0, 0)) << "seed " << seed;
    }
  }
}

TEST(ContinualDir, BackwardIsUnreachableWithoutTheLandmarkAhead) {
  Environment env(continualConfig());
  env.reset(3);
  // Far behind the negative landmark: the first change must come from ahead.
  placeTorso(env, env.trigger().nextNegativeLandmark() - 5.0);
  for (int k = 0; k < 20; ++k) ASSERT_EQ(env.step(kZero).task.params[0], 1.0);
  EXPECT_EQ(env.currentTask().params[0], 1.0);
  // A robot that does not run never gets there: a whole episode standing still.
  env.reset(4);
  while (!env.episodeOver()) ASSERT_EQ(env.step(kZero).task.params[0], 1.0);
}

TEST(ContinualDir, LandmarkAheadUnlocksBackwardThenBothSidesFlip) {
  Environment env(continualConfig());
  env.reset(5);
  const double ahead = env.trigger().nextPositiveLandmark();
  EXPECT_GE(ahead, 10.0);
  placeTorso(env, ahead + 0.1);
  EXPECT_EQ(env.step(kZero).task.params[0], 1.0) << "the crossing step is still forward";
  EXPECT_EQ(env.currentTask(), goalDirectionTask(-1.0, 1));
  // From now on the landmark behind flips it back, like cheetah-non-stationary-dir.
  placeTorso(env, env.trigger().nextNegativeLandmark() - 0.1);
  env.step(kZero);
  EXPECT_EQ(env.currentTask().params[0], 1.0);
  placeTorso(env, env.trigger().nextPositiveLandmark() + 0.1);
  env.step(kZero);
  EXPECT_EQ(env.currentTask().params[0], -1.0);
  // And a new episode locks it again.
  env.reset(6);
  EXPECT_EQ(env.currentTask().params[0], 1.0);
  placeTorso(env, env.trigger().nextNegativeLandmark() - 0.1);
  env.step(kZero);
  EXPECT_EQ(env.currentTask().params[0], 1.0);
}

TEST(ContinualDir, CommandsStillReachEitherDirection) {
  Environment env(continualConfig());
  env.reset(1);
  env.setTask(goalDirectionTask(-1.0));
  EXPECT_EQ(env.step(kZero).task, goalDirectionTask(-1.0, 1));
  EXPECT_EQ(env.reset(2, goalDirectionTask(-1.0)).task.params[0], -1.0);
}

TEST(TaskTrigger, FirstLandmarkSides) {
  for (LandmarkSide side : {LandmarkSide::Either, LandmarkSide::Positive, LandmarkSide::Negative}) {
    TriggerConfig c;
    c.mode = TriggerMode::Location;
    c.first_landmark = side;
    TaskTrigger trigger(c);
    std::mt19937_64 rng(1);
    trigger.reset(rng);
    EXPECT_EQ(trigger.update(trigger.nextNegativeLandmark() - 1.0, rng), side != LandmarkSide::Positive)
        << toString(side);
    trigger.reset(rng);
    EXPECT_EQ(trigger.update(trigger.nextPositiveLandmark() + 1.0, rng),
              side != LandmarkSide::Negative)
        << toString(side);
    // After any change both sides count.
    trigger.reset(rng);
    const double first = side == LandmarkSide::Negative ? trigger.nextNegativeLandmark() - 1
                                                        : trigger.nextPositiveLandmark() + 1;
    ASSERT_TRUE(trigger.update(first, rng));
    const double other = side == LandmarkSide::Negative ? trigger.nextPositiveLandmark() + 1
                                                        : trigger.nextNegativeLandmark() - 1;
    EXPECT_TRUE(trigger.update(other, rng)) << toString(side);
  }
}

TEST(ContinualDir, ConfigErrors) {
  auto load = [](const std::string& env) { return EnvConfig::fromYaml(YAML::Load(env)); };
  EXPECT_THROW(load("{trigger: {first_landmark: front}}"), std::invalid_argument);
  EXPECT_THROW(load("{tasks: {family: goal_direction, start_task: 2}}"), std::invalid_argument)
      << "the direction set has tasks 0 and 1 only";
  EXPECT_THROW(load("{tasks: {family: goal_velocity, num_test: 3, start_task: 5}}"),
               std::invalid_argument);
  EXPECT_THROW(load("{tasks: {start_task: -2}}"), std::invalid_argument);
  EXPECT_EQ(load("{tasks: {family: goal_direction, start_task: 1}}").tasks.start_task, 1);
}

}  // namespace
}  // namespace cemrl
