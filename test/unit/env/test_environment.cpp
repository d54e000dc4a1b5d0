// Environment: determinism, observation and reward against MuJoCo itself, frame skip,
// action handling, divergence, monotonic time.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "cemrl/env/environment.h"

namespace cemrl {
namespace {

EnvConfig velocityConfig() {
  EnvConfig c;
  c.episode_length = 50;
  c.trigger.mode = TriggerMode::None;
  return c;
}

Eigen::VectorXd testAction(int dim, int step) {
  Eigen::VectorXd a(dim);
  for (int i = 0; i < dim; ++i) a[i] = std::sin(0.3 * step + i);
  return a;
}

TEST(Environment, DimensionsAndTiming) {
  Environment env(velocityConfig());
  EXPECT_EQ(env.observationDim(), 20);
  EXPECT_EQ(env.actionDim(), 6);
  EXPECT_DOUBLE_EQ(env.dt(), 0.05);
}

TEST(Environment, SameSeedSameTransitions) {
  EnvConfig c = velocityConfig();
  c.trigger.mode = TriggerMode::Time;
  c.trigger.min_interval_steps = 5;
  c.trigger.max_interval_steps = 10;
  Environment a(c), b(c);
  a.reset(42);
  b.reset(42);
  for (int k = 0; k < 40; ++k) {
    const Transition& ta = a.step(testAction(6, k));
    const Transition& tb = b.step(testAction(6, k));
    ASSERT_EQ(ta.next_state, tb.next_state) << "step " << k;
    ASSERT_EQ(ta.reward, tb.reward) << "step " << k;
    ASSERT_EQ(ta.task, tb.task) << "step " << k;
  }
}

TEST(Environment, DifferentSeedsDifferentStarts) {
  Environment env(velocityConfig());
  const Eigen::VectorXd s1 = env.reset(1).next_state;
  const Eigen::VectorXd s2 = env.reset(2).next_state;
  EXPECT_GT((s1 - s2).norm(), 1e-3);
  EXPECT_EQ(env.reset(1).next_state, s1);
}

TEST(Environment, ResetNoiseWithinBounds) {
  Environment env(velocityConfig());
  const mjModel* m = env.sim().model();
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed);
    for (int i = 0; i < m->nq; ++i) {
      EXPECT_LE(std::abs(env.sim().data()->qpos[i] - m->qpos0[i]), 0.1 + 1e-12);
    }
  }
}

TEST(Environment, ObservationIsQposWithoutRootxTorsoPositionQvel) {
  Environment env(velocityConfig());
  env.reset(3);
  const Transition& t = env.step(testAction(6, 0));
  const mjData* d = env.sim().data();
  const int torso = env.sim().bodyId("torso");
  ASSERT_EQ(t.next_state.size(), 20);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(t.next_state[i], d->qpos[i + 1]) << "qpos " << i + 1;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(t.next_state[8 + i], d->xpos[3 * torso + i]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(t.next_state[11 + i], d->qvel[i]) << "qvel " << i;
}

TEST(Environment, ForwardPositionCanBeLeftOutOfTheObservation) {
  EnvConfig c = velocityConfig();
  Environment full(c);
  c.observe_forward_position = false;
  Environment without(c);
  ASSERT_EQ(without.observationDim(), 19);
  double moved = 0;
  for (int step = 0; step < 30; ++step) {
    const Transition& a = step == 0 ? full.reset(7) : full.step(testAction(6, step));
    const Transition& b = step == 0 ? without.reset(7) : without.step(testAction(6, step));
    ASSERT_EQ(b.next_state.size(), 19);
    // Everything but index 8 (torso x), in the same order; the rest is untouched.
    EXPECT_EQ(b.next_state.head(8), a.next_state.head(8)) << "step " << step;
    EXPECT_EQ(b.next_state.tail(11), a.next_state.tail(11)) << "step " << step;
    EXPECT_EQ(b.reward, a.reward) << "step " << step;
    EXPECT_EQ(b.forward_position, a.forward_position) << "step " << step;
    moved = std::max(moved, std::abs(a.next_state[8] - a.state[8]));
  }
  EXPECT_GT(moved, 1e-3) << "the test needs a robot whose x changes";
}

TEST(Environment, StepIsFiveRawMujocoStepsAndRewardMatchesHandComputation) {
  Environment env(velocityConfig());
  env.reset(5, goalVelocityTask(1.5));
  const mjModel* m = env.sim().model();
  mjData* raw = mj_makeData(m);
  const mjData* d = env.sim().data();
  for (int k = 0; k < 10; ++k) {
    // Mirror the environment's state into a separate mjData and step it by hand.
    raw->time = d->time;
    for (int i = 0; i < m->nq; ++i) raw->qpos[i] = d->qpos[i];
    for (int i = 0; i < m->nv; ++i) raw->qvel[i] = d->qvel[i];
    for (int i = 0; i < m->nv; ++i) raw->qacc_warmstart[i] = d->qacc_warmstart[i];
    Eigen::VectorXd a = testAction(6, k);
    for (int i = 0; i < 6; ++i) raw->ctrl[i] = a[i];
    const double x_before = raw->qpos[0];
    for (int s = 0; s < 5; ++s) mj_step(m, raw);

    const Transition& t = env.step(a);
    for (int i = 0; i < m->nq; ++i) ASSERT_NEAR(d->qpos[i], raw->qpos[i], 1e-12) << "qpos " << i;
    const double v = (raw->qpos[0] - x_before) / 0.05;
    const double expected = -std::abs(v - 1.5) - 0.05 * a.squaredNorm();
    EXPECT_NEAR(t.forward_velocity, v, 1e-9);
    EXPECT_NEAR(t.reward, expected, 1e-9) << "step " << k;
  }
  mj_deleteData(raw);
}

TEST(Environment, DirectionRewardIsDirectionTimesVelocityMinusControlCost) {
  EnvConfig c = velocityConfig();
  c.tasks.family = TaskFamily::GoalDirection;
  Environment env(c);
  env.reset(1, goalDirectionTask(-1.0));
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd a = testAction(6, k);
    const Transition& t = env.step(a);
    EXPECT_NEAR(t.reward, -1.0 * t.forward_velocity - 0.05 * a.squaredNorm(), 1e-12);
  }
}

TEST(Environment, ResetMarkerAndTruncation) {
  EnvConfig c = velocityConfig();
  c.episode_length = 7;
  Environment env(c);
  const Transition& r = env.reset(1);
  EXPECT_TRUE(r.reset);
  EXPECT_EQ(r.step, 0);
  EXPECT_EQ(r.episode, 1u);
  const Eigen::VectorXd initial = r.next_state;
  Eigen::VectorXd previous = initial;
  for (int k = 1; k <= 7; ++k) {
    const Transition& t = env.step(Eigen::VectorXd::Zero(6));
    EXPECT_FALSE(t.reset);
    EXPECT_EQ(t.step, k);
    EXPECT_EQ(t.state, previous);
    previous = t.next_state;
    EXPECT_EQ(t.truncated, k == 7);
    EXPECT_FALSE(t.done);
  }
  EXPECT_TRUE(env.episodeOver());
  EXPECT_THROW(env.step(Eigen::VectorXd::Zero(6)), std::logic_error);
  EXPECT_EQ(env.reset(2).episode, 2u);
}

TEST(Environment, TimeIsMonotonicAcrossResets) {
  EnvConfig c = velocityConfig();
  c.episode_length = 3;
  Environment env(c);
  double last = -1.0;
  for (int episode = 0; episode < 4; ++episode) {
    EXPECT_GT(env.reset(episode).time, last);
    last = env.time();
    while (!env.episodeOver()) {
      EXPECT_NEAR(env.step(Eigen::VectorXd::Zero(6)).time - last, 0.05, 1e-12);
      last = env.time();
    }
  }
}

TEST(Environment, BadActionsAreRejectedOrClipped) {
  Environment env(velocityConfig());
  env.reset(1);
  EXPECT_THROW(env.step(Eigen::VectorXd::Zero(5)), std::invalid_argument);
  EXPECT_THROW(env.step(Eigen::VectorXd::Zero(7)), std::invalid_argument);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(6);
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(env.step(nan), std::invalid_argument);
  nan[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(env.step(nan), std::invalid_argument);
  EXPECT_EQ(env.lastTransition().step, 0) << "a rejected action must not step";

  Eigen::VectorXd big(6);
  big << 5.0, -3.0, 0.5, 1.0, -1.0, 1.0001;
  const Transition& t = env.step(big);
  EXPECT_EQ(env.lastClippedCount(), 3);
  Eigen::VectorXd expected(6);
  expected << 1.0, -1.0, 0.5, 1.0, -1.0, 1.0;
  EXPECT_EQ(t.action, expected);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(env.sim().data()->ctrl[i], expected[i]);
}

TEST(Environment, DivergenceEndsTheEpisodeFlagged) {
  Environment env(velocityConfig());
  env.reset(1);
  const Eigen::VectorXd before = env.step(Eigen::VectorXd::Zero(6)).next_state;
  // Test hook: corrupt the physics state directly.
  env.sim().data()->qvel[3] = std::numeric_limits<double>::quiet_NaN();
  const Transition& t = env.step(Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(t.diverged);
  EXPECT_TRUE(t.truncated);
  EXPECT_FALSE(t.done);
  EXPECT_TRUE(t.next_state.allFinite());
  EXPECT_EQ(t.next_state, before);
  EXPECT_EQ(t.reward, 0.0);
  EXPECT_TRUE(env.episodeOver());
  // The next episode is clean.
  const Transition& r = env.reset(2);
  EXPECT_TRUE(r.next_state.allFinite());
  EXPECT_FALSE(env.step(Eigen::VectorXd::Zero(6)).diverged);
}

TEST(Environment, HugeVelocitiesAreCaughtAsDivergence) {
  Environment env(velocityConfig());
  env.reset(1);
  env.sim().data()->qvel[0] = 1e30;
  bool diverged = false;
  for (int k = 0; k < 5 && !diverged; ++k) diverged = env.step(Eigen::VectorXd::Zero(6)).diverged;
  EXPECT_TRUE(diverged);
}

TEST(Environment, UnknownRobotAndMissingModelFailClearly) {
  EnvConfig c = velocityConfig();
  c.robot = "quadruped_x";
  try {
    Environment env(c);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("quadruped_x"), std::string::npos) << e.what();
  }
  c = velocityConfig();
  c.model_file = "/nonexistent/cheetah.xml";
  EXPECT_THROW(Environment env(c), std::runtime_error);
}

TEST(Environment, TaskOfWrongFamilyIsRefused) {
  Environment env(velocityConfig());
  env.reset(1);
  EXPECT_THROW(env.setTask(goalDirectionTask(1.0)), std::invalid_argument);
  EXPECT_THROW(env.reset(1, goalDirectionTask(1.0)), std::invalid_argument);
  EXPECT_THROW(env.setTask(goalVelocityTask(std::nan(""))), std::invalid_argument);
  Task two_params = goalVelocityTask(1.0);
  two_params.params.push_back(2.0);
  EXPECT_THROW(env.setTask(two_params), std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
