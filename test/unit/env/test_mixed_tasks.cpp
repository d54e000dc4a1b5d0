// cheetah-mixed-tasks: three base tasks (goal velocity, rollover, stand-up) in one
// environment. Rewards and observations against MuJoCo's own state, task sets that hold
// all three, triggers and commands that switch between them, config errors.
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "cemrl/env/environment.h"
#include "cemrl/env/task_reward.h"
#include "cemrl/config/cemrl_config.h"

namespace cemrl {
namespace {

const std::vector<TaskFamily> kMixed = {TaskFamily::GoalVelocity, TaskFamily::Rollover,
                                        TaskFamily::StandUp};

EnvConfig mixedConfig(TriggerMode mode = TriggerMode::None) {
  EnvConfig c;
  c.episode_length = 1000;
  c.tasks.family = TaskFamily::GoalVelocity;
  c.tasks.base_tasks = kMixed;
  c.tasks.low = 1.0;
  c.tasks.high = 3.0;
  c.tasks.num_train = 6;
  c.tasks.num_test = 4;
  c.trigger.mode = mode;
  return c;
}

Eigen::VectorXd testAction(int step) {
  Eigen::VectorXd a(6);
  for (int i = 0; i < 6; ++i) a[i] = std::sin(0.3 * step + i);
  return a;
}

const Eigen::VectorXd kZero = Eigen::VectorXd::Zero(6);

void placeTorso(Environment& env, double x) {
  env.sim().data()->qpos[env.sim().qposAddress("rootx")] = x;
}

TEST(Task, NewFamiliesByName) {
  EXPECT_EQ(taskFamilyFromString("rollover"), TaskFamily::Rollover);
  EXPECT_EQ(taskFamilyFromString("stand_up"), TaskFamily::StandUp);
  EXPECT_EQ(rolloverTask(-1.0).name(), "rollover");
  EXPECT_EQ(standUpTask().name(), "stand_up");
  try {
    taskFamilyFromString("backflip");
    FAIL() << "an unknown family must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("backflip"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("stand_up"), std::string::npos) << "lists the known";
  }
}

TEST(Task, ValidationOfNewFamilies) {
  EXPECT_NO_THROW(validateTask(rolloverTask(1.0)));
  EXPECT_NO_THROW(validateTask(rolloverTask(-1.0)));
  EXPECT_NO_THROW(validateTask(standUpTask()));
  EXPECT_THROW(validateTask(Task{TaskFamily::Rollover, -1, {0.5}}), std::invalid_argument);
  EXPECT_THROW(validateTask(Task{TaskFamily::Rollover, -1, {}}), std::invalid_argument);
  EXPECT_THROW(validateTask(Task{TaskFamily::StandUp, -1, {1.0}}), std::invalid_argument)
      << "stand_up has no sub-tasks: its one parameter is 0";
  EXPECT_THROW(validateTask(Task{TaskFamily::StandUp, -1, {}}), std::invalid_argument);
}

TEST(TaskReward, EachBaseTaskByHand) {
  StepMeasures m;
  m.forward_velocity = 1.25;
  m.pitch_velocity = -3.5;
  m.height = 0.375;
  const double w = 0.05, sq = 2.0;  // control cost 0.1
  EXPECT_DOUBLE_EQ(taskReward(goalVelocityTask(2.0), m, w, sq, 1.0), -0.75 - 0.1);
  EXPECT_DOUBLE_EQ(taskReward(goalDirectionTask(-1.0), m, w, sq, 10.0), -12.5 - 0.1);
  EXPECT_DOUBLE_EQ(taskReward(rolloverTask(1.0), m, w, sq, 1.0), -3.5 - 0.1);
  EXPECT_DOUBLE_EQ(taskReward(rolloverTask(-1.0), m, w, sq, 1.0), 3.5 - 0.1);
  EXPECT_DOUBLE_EQ(taskReward(standUpTask(), m, w, sq, 1.0), 0.375 - 0.1);
}

TEST(MixedTasks, TaskSetsHoldAllThreeBaseTasks) {
  const TaskSet set(mixedConfig().tasks);
  for (TaskSplit split : {TaskSplit::Train, TaskSplit::Test}) {
    const auto& tasks = set.tasks(split);
    // Fixed tasks first, at the same index in both splits; then the goal velocities.
    ASSERT_EQ(tasks.size(), split == TaskSplit::Train ? 9u : 7u);
    EXPECT_EQ(tasks[0], rolloverTask(1.0, 0));
    EXPECT_EQ(tasks[1], rolloverTask(-1.0, 1));
    EXPECT_EQ(tasks[2], standUpTask(2));
    for (size_t i = 3; i < tasks.size(); ++i) {
      EXPECT_EQ(tasks[i].family, TaskFamily::GoalVelocity);
      EXPECT_EQ(tasks[i].index, static_cast<int>(i));
      EXPECT_GE(tasks[i].params[0], 1.0);
      EXPECT_LE(tasks[i].params[0], 3.0);
    }
  }
  EXPECT_NE(set.tasks(TaskSplit::Train)[3].params, set.tasks(TaskSplit::Test)[3].params)
      << "test tasks are new goal velocities";
}

TEST(MixedTasks, DrawsAreUniformOverBaseTasksAndAvoidTheCurrentTask) {
  const TaskSet set(mixedConfig().tasks);
  std::mt19937_64 rng(3);
  std::map<TaskFamily, int> count;
  const int n = 6000;
  for (int i = 0; i < n; ++i) ++count[set.draw(TaskSplit::Train, rng).family];
  for (TaskFamily f : kMixed) {
    EXPECT_NEAR(count[f] / double(n), 1.0 / 3.0, 0.03) << toString(f);
  }
  for (int other = 0; other < 9; ++other) {
    for (int i = 0; i < 200; ++i) {
      ASSERT_NE(set.draw(TaskSplit::Train, rng, other).index, other);
    }
  }
}

TEST(MixedTasks, ObservationIsTheCheetahsAndIndependentOfTheTask) {
  Environment env(mixedConfig());
  EnvConfig vel = mixedConfig();
  vel.tasks.base_tasks.clear();
  Environment plain(vel);
  env.reset(4, rolloverTask(1.0));
  plain.reset(4, goalVelocityTask(1.0));
  const mjData* d = env.sim().data();
  const int torso = env.sim().bodyId("torso");
  for (int k = 0; k < 20; ++k) {
    const Transition& t = env.step(testAction(k));
    ASSERT_EQ(t.next_state.size(), 20);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(t.next_state[i], d->qpos[i + 1]);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(t.next_state[8 + i], d->xpos[3 * torso + i]);
    for (int i = 0; i < 9; ++i) EXPECT_EQ(t.next_state[11 + i], d->qvel[i]);
    EXPECT_EQ(t.next_state, plain.step(testAction(k)).next_state) << "the task sets rewards only";
  }
}

// Reward of every base task from raw qpos before and after each step.
TEST(MixedTasks, RewardsMatchHandComputation) {
  Environment env(mixedConfig());
  const int rootx = env.sim().qposAddress("rootx");
  const int rootz = env.sim().qposAddress("rootz");
  const int rooty = env.sim().qposAddress("rooty");
  const int torso = env.sim().bodyId("torso");
  const mjData* d = env.sim().data();
  const mjModel* m = env.sim().model();
  // mj_step leaves xpos one substep behind qpos: the kinematics of the final state are
  // computed on a scratch copy.
  mjData* scratch = mj_makeData(m);
  for (const Task& task : {goalVelocityTask(2.0), rolloverTask(1.0), rolloverTask(-1.0),
                           standUpTask()}) {
    env.reset(9, task);
    double pitch_seen = 0, height_seen = 0;
    for (int k = 0; k < 30; ++k) {
      const double x0 = d->qpos[rootx], y0 = d->qpos[rooty];
      const Eigen::VectorXd a = testAction(k);
      const Transition& t = env.step(a);
      const double v = (d->qpos[rootx] - x0) / 0.05;
      const double w = (d->qpos[rooty] - y0) / 0.05;
      const double h = d->qpos[rootz];
      // The height is the torso's above its 0.7 m starting height.
      for (int i = 0; i < m->nq; ++i) scratch->qpos[i] = d->qpos[i];
      mj_kinematics(m, scratch);
      EXPECT_NEAR(h, scratch->xpos[3 * torso + 2] - 0.7, 1e-12);
      double expected = -0.05 * a.squaredNorm();
      if (task.family == TaskFamily::GoalVelocity) expected += -std::abs(v - 2.0);
      if (task.family == TaskFamily::Rollover) expected += task.params[0] * w;
      if (task.family == TaskFamily::StandUp) expected += h;
      EXPECT_NEAR(t.reward, expected, 1e-9) << task.describe() << " step " << k;
      EXPECT_EQ(t.task.family, task.family) << "transitions carry the base task";
      EXPECT_EQ(t.task.name(), task.name());
      pitch_seen = std::max(pitch_seen, std::abs(w));
      height_seen = std::max(height_seen, std::abs(h));
    }
    EXPECT_GT(pitch_seen, 0.1) << "the test needs a torso that turns";
    EXPECT_GT(height_seen, 0.01) << "and one that moves up and down";
  }
  mj_deleteData(scratch);
}

// The sign convention of the comment in task_reward.h: rooty > 0 takes the head down.
TEST(MixedTasks, PositiveRootyPitchesTheHeadDown) {
  Environment env(mixedConfig());
  env.reset(1);
  mjData* d = env.sim().data();
  for (int i = 0; i < env.sim().model()->nq; ++i) d->qpos[i] = 0;
  env.sim().forward();
  const int head = mj_name2id(env.sim().model(), mjOBJ_GEOM, "head");
  const double level = d->geom_xpos[3 * head + 2];
  d->qpos[env.sim().qposAddress("rooty")] = 0.3;
  env.sim().forward();
  EXPECT_LT(d->geom_xpos[3 * head + 2], level - 0.1);
}

TEST(MixedTasks, ResetsDrawEveryBaseTask) {
  Environment env(mixedConfig());
  std::set<TaskFamily> seen;
  for (uint64_t seed = 0; seed < 60; ++seed) seen.insert(env.reset(seed).task.family);
  EXPECT_EQ(seen.size(), 3u);
}

TEST(MixedTasks, TimeTriggerSwitchesBetweenBaseTasks) {
  EnvConfig c = mixedConfig(TriggerMode::Time);
  c.trigger.min_interval_steps = 5;
  c.trigger.max_interval_steps = 10;
  Environment env(c);
  env.reset(2);
  std::set<std::pair<TaskFamily, TaskFamily>> switches;
  Task last = env.currentTask();
  int changes = 0;
  for (int k = 0; k < 600; ++k) {
    const Transition& t = env.step(kZero);
    if (!(t.task == last)) {
      ++changes;
      EXPECT_NE(t.task.index, last.index);
      switches.insert({last.family, t.task.family});
      last = t.task;
    }
  }
  EXPECT_GE(changes, 55);
  // Every ordered pair of different base tasks occurs.
  for (TaskFamily a : kMixed) {
    for (TaskFamily b : kMixed) {
      if (a != b) {
        EXPECT_TRUE(switches.count({a, b})) << toString(a) << " -> " << toString(b);
      }
    }
  }
}

TEST(MixedTasks, LocationTriggerRedrawsAcrossBaseTasks) {
  Environment env(mixedConfig(TriggerMode::Location));
  int family_changes = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed, standUpTask());
    placeTorso(env, env.trigger().nextPositiveLandmark() + 0.1);
    env.step(kZero);
    const Task& now = env.currentTask();
    EXPECT_NE(now.index, 2) << "a landmark changes the task";
    family_changes += now.family != TaskFamily::StandUp;
  }
  EXPECT_EQ(family_changes, 20) << "stand-up is the only task of its base task";
}

TEST(MixedTasks, CommandsSwitchBaseTaskAndTakeCanonicalIndices) {
  Environment env(mixedConfig(TriggerMode::Command));
  env.reset(5, goalVelocityTask(1.5));
  env.setTask(rolloverTask(-1.0));
  EXPECT_EQ(env.currentTask().family, TaskFamily::GoalVelocity) << "applies from the next step";
  const Transition& t = env.step(kZero);
  EXPECT_EQ(t.task, rolloverTask(-1.0, 1));
  env.setTask(standUpTask());
  EXPECT_EQ(env.step(kZero).task, standUpTask(2));
  env.setTask(goalVelocityTask(2.75));
  EXPECT_EQ(env.step(kZero).task, goalVelocityTask(2.75, -1));
  EXPECT_THROW(env.setTask(rolloverTask(0.0)), std::invalid_argument);
  EXPECT_THROW(env.setTask(goalDirectionTask(1.0)), std::invalid_argument)
      << "goal_direction is not one of this environment's base tasks";
}

TEST(MixedTasks, SingleFamilyEnvironmentsRejectTheNewTasks) {
  EnvConfig c;
  c.trigger.mode = TriggerMode::None;
  Environment env(c);
  EXPECT_THROW(env.setTask(rolloverTask(1.0)), std::invalid_argument);
  EXPECT_THROW(env.reset(1, standUpTask()), std::invalid_argument);
}

TEST(MixedTasks, ConfigErrors) {
  auto load = [](const std::string& tasks) {
    return EnvConfig::fromYaml(YAML::Load("{tasks: " + tasks + "}"));
  };
  const EnvConfig ok = load("{base_tasks: [goal_velocity, rollover, stand_up]}");
  EXPECT_EQ(ok.tasks.baseTasks(), kMixed);
  EXPECT_EQ(ok.tasks.family, TaskFamily::GoalVelocity) << "the first base task";
  EXPECT_TRUE(ok.tasks.mixed());
  EXPECT_FALSE(load("{family: goal_direction}").tasks.mixed());
  try {
    load("{base_tasks: [goal_velocity, rolover]}");
    FAIL() << "an unknown base task must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rolover"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("base_tasks"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load("{family: backflip}"), std::invalid_argument);
  EXPECT_THROW(load("{base_tasks: [rollover, rollover]}"), std::invalid_argument);
  EXPECT_THROW(load("{base_tasks: []}"), std::invalid_argument);
  EXPECT_THROW(load("{family: stand_up, base_tasks: [goal_velocity, stand_up]}"),
               std::invalid_argument)
      << "family and base_tasks together contradict";
  EXPECT_THROW(load("{base_tasks: rollover}"), std::invalid_argument);
  // Rollover and stand-up need the planar root joints (rooty, rootz).
  EnvConfig ant = EnvConfig::fromYaml(YAML::Load(
      "{robot: ant, tasks: {base_tasks: [goal_velocity, stand_up]}, trigger: {mode: none}}"));
  try {
    Environment env(ant);
    FAIL() << "stand_up on the ant must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stand_up"), std::string::npos) << e.what();
  }
}

TEST(MixedTasks, ShippedConfig) {
  const CemrlConfig c = CemrlConfig::fromFile(packageDir() + "/config/cheetah_mixed_tasks.yaml");
  EXPECT_EQ(c.encoder.num_classes, 3);
  EXPECT_TRUE(c.reconstruction.class_supervision) << "one class per base task, from labels";
  EXPECT_EQ(c.env.tasks.baseTasks(), kMixed);
  EXPECT_EQ(c.env.robot, "half_cheetah");
  Environment env(c.env);
  std::set<TaskFamily> seen;
  for (const Task& t : env.taskSet().tasks(TaskSplit::Train)) seen.insert(t.family);
  EXPECT_EQ(seen.size(), 3u);
}

}  // namespace
}  // namespace cemrl
