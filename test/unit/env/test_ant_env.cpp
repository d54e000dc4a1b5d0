// The ant environment: shipped configs, observation and rewards (velocity and
// direction, with the contact cost) against a mirrored raw mj_step loop, healthy-state
// termination, triggers, determinism, and a random policy that runs without diverging.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "cemrl/env/ant.h"
#include "cemrl/env/environment.h"
#include "cemrl/io/config_reader.h"
#include "cemrl/config/cemrl_config.h"
#include "robot_env_checks.h"

namespace cemrl {
namespace {

constexpr int kObs = 30;
constexpr int kAct = 8;
constexpr double kDt = 0.05;

using robot_env_checks::shipped;

EnvConfig testConfig(const std::string& name = "ant_non_stationary_vel") {
  EnvConfig c = shipped(name);
  c.episode_length = 100;
  c.trigger.mode = TriggerMode::None;
  return c;
}

Eigen::VectorXd testAction(int step) {
  Eigen::VectorXd a(kAct);
  for (int i = 0; i < kAct; ++i) a[i] = 0.7 * std::sin(0.4 * step + i);
  return a;
}

// The contact cost's sum written out from the raw data: clip(cfrc_ext, -1, 1)^2 over
// all bodies, after MuJoCo's post-constraint pass that fills cfrc_ext.
double handContactSum(const mjModel* m, mjData* d) {
  mj_rnePostConstraint(m, d);
  double sum = 0.0;
  for (int i = 0; i < 6 * m->nbody; ++i) {
    const double f = std::min(1.0, std::max(-1.0, static_cast<double>(d->cfrc_ext[i])));
    sum += f * f;
  }
  return sum;
}

TEST(AntEnv, ShippedConfigsSayTheRobotsSettings) {
  for (const char* name : {"ant_non_stationary_vel", "ant_stationary_vel", "ant_non_stationary_dir",
                           "ant_stationary_dir"}) {
    SCOPED_TRACE(name);
    const EnvConfig c = shipped(name);
    const bool dir = c.tasks.family == TaskFamily::GoalDirection;
    EXPECT_EQ(c.robot, "ant");
    EXPECT_EQ(c.frame_skip, 5);
    EXPECT_DOUBLE_EQ(c.ctrl_cost_weight, 0.5);
    EXPECT_DOUBLE_EQ(c.contact_cost_weight, 5e-4);
    EXPECT_DOUBLE_EQ(c.alive_bonus, 1.0);
    EXPECT_DOUBLE_EQ(c.direction_reward_weight, 10.0);
    ASSERT_EQ(c.healthy_z_range.size(), 2u);
    EXPECT_DOUBLE_EQ(c.healthy_z_range[0], dir ? 0.3 : 0.2);
    EXPECT_DOUBLE_EQ(c.healthy_z_range[1], dir ? 10.0 : 1.0);
    if (!dir) {
      EXPECT_DOUBLE_EQ(c.tasks.low, 1.0);
      EXPECT_DOUBLE_EQ(c.tasks.high, 5.0);
    }
    Environment env(c);
    EXPECT_EQ(env.observationDim(), kObs);
    EXPECT_EQ(env.actionDim(), kAct);
    EXPECT_NEAR(env.dt(), kDt, 1e-15);
    const CemrlConfig full = CemrlConfig::fromFile(packageDir() + "/config/" + name + ".yaml");
    EXPECT_GE(full.encoder.context_length, 20) << "the released code's ant: T = 20-30";
    EXPECT_LE(full.encoder.context_length, 30);
    EXPECT_EQ(full.encoder.num_classes, dir ? 2 : 1);
    EXPECT_EQ(full.sac.obs_dim, kObs);
  }
  EXPECT_EQ(shipped("ant_non_stationary_vel").episode_length, 800);
  EXPECT_EQ(shipped("ant_non_stationary_dir").trigger.mode, TriggerMode::Location);
  EXPECT_EQ(shipped("ant_stationary_vel").episode_length, 200);
  EXPECT_EQ(shipped("ant_stationary_dir").trigger.mode, TriggerMode::None);
}

TEST(AntEnv, ObservationIsQposWithoutXyQvelTorsoPosition) {
  Environment env(testConfig());
  env.reset(3);
  const Transition& t = env.step(testAction(0));
  const mjData* d = env.sim().data();
  const int torso = env.sim().bodyId("torso");
  ASSERT_EQ(t.next_state.size(), kObs);
  for (int i = 0; i < 13; ++i) EXPECT_EQ(t.next_state[i], d->qpos[i + 2]) << "qpos " << i + 2;
  for (int i = 0; i < 14; ++i) EXPECT_EQ(t.next_state[13 + i], d->qvel[i]) << "qvel " << i;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(t.next_state[27 + i], d->xpos[3 * torso + i]);
  EXPECT_EQ(env.robot().actuatedJoints().size(), 8u);
  EXPECT_EQ(t.forward_position, d->qpos[0]);
}

TEST(AntEnv, ResetNoiseKeepsTheQuaternionUnit) {
  Environment env(testConfig());
  const mjModel* m = env.sim().model();
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const Transition& r = env.reset(seed);
    const mjData* d = env.sim().data();
    EXPECT_NEAR(std::sqrt(d->qpos[3] * d->qpos[3] + d->qpos[4] * d->qpos[4] +
                          d->qpos[5] * d->qpos[5] + d->qpos[6] * d->qpos[6]),
                1.0, 1e-12);
    for (int i : {0, 1, 2, 7, 8, 9, 10, 11, 12, 13, 14}) {
      EXPECT_LE(std::abs(d->qpos[i] - m->qpos0[i]), 0.1 + 1e-15) << "qpos " << i;
    }
    EXPECT_EQ(r.next_state[1], d->qpos[3]) << "the observed quaternion is the normalised one";
  }
}

// Mirrors the environment's state into a separate mjData, steps it by hand 5 times and
// checks the environment's step and reward against it.
void expectStepsMatchRawMujoco(EnvConfig c, const Task& task, int settle_steps) {
  Environment env(c);
  env.reset(5, task);
  for (int k = 0; k < settle_steps; ++k) env.step(Eigen::VectorXd::Zero(kAct));
  const mjModel* m = env.sim().model();
  mjData* raw = mj_makeData(m);
  const mjData* d = env.sim().data();
  double largest_contact = 0.0;
  for (int k = 0; k < 20 && !env.episodeOver(); ++k) {
    raw->time = d->time;
    for (int i = 0; i < m->nq; ++i) raw->qpos[i] = d->qpos[i];
    for (int i = 0; i < m->nv; ++i) raw->qvel[i] = d->qvel[i];
    for (int i = 0; i < m->nv; ++i) raw->qacc_warmstart[i] = d->qacc_warmstart[i];
    const Eigen::VectorXd a = testAction(k);
    for (int i = 0; i < kAct; ++i) raw->ctrl[i] = a[i];
    const double x_before = raw->qpos[0];
    for (int s = 0; s < 5; ++s) mj_step(m, raw);
    const double contact = handContactSum(m, raw);
    largest_contact = std::max(largest_contact, contact);

    const Transition& t = env.step(a);
    for (int i = 0; i < m->nq; ++i) ASSERT_NEAR(d->qpos[i], raw->qpos[i], 1e-12) << "qpos " << i;
    const double v = (raw->qpos[0] - x_before) / kDt;
    EXPECT_NEAR(t.forward_velocity, v, 1e-9);
    const double task_term = task.family == TaskFamily::GoalVelocity
                                 ? -std::abs(v - task.params[0])
                                 : 10.0 * task.params[0] * v;
    const double expected = task_term - 0.5 * a.squaredNorm() - 5e-4 * contact + 1.0;
    EXPECT_NEAR(t.reward, expected, 1e-9) << "step " << k;
    const double z = raw->qpos[2];
    EXPECT_EQ(t.done, !(z >= c.healthy_z_range[0] && z <= c.healthy_z_range[1])) << "step " << k;
  }
  EXPECT_GT(largest_contact, 0.1) << "the ant stands on the floor: the contact cost must not be 0";
  mj_deleteData(raw);
}

TEST(AntEnv, VelocityRewardMatchesRawMujocoAndHandComputation) {
  expectStepsMatchRawMujoco(testConfig(), goalVelocityTask(2.0), 20);
}

TEST(AntEnv, DirectionRewardMatchesRawMujocoAndHandComputation) {
  expectStepsMatchRawMujoco(testConfig("ant_non_stationary_dir"), goalDirectionTask(-1.0), 20);
  expectStepsMatchRawMujoco(testConfig("ant_non_stationary_dir"), goalDirectionTask(1.0), 20);
}

TEST(AntEnv, ContactCostDoesNotChangeTheTrajectory) {
  EnvConfig with = testConfig();
  EnvConfig without = testConfig();
  without.contact_cost_weight = 0.0;
  Environment a(with), b(without);
  a.reset(8);
  b.reset(8);
  double cost_seen = 0.0;
  for (int k = 0; k < 40 && !a.episodeOver(); ++k) {
    const Transition& ta = a.step(testAction(k));
    const Transition& tb = b.step(testAction(k));
    ASSERT_EQ(ta.next_state, tb.next_state) << "step " << k;
    cost_seen = std::max(cost_seen, tb.reward - ta.reward);
  }
  EXPECT_GT(cost_seen, 0.0) << "the contact cost must lower the reward";
}

TEST(AntEnv, UnhealthyStateEndsTheEpisodeAsATerminal) {
  // The torso sphere (r 0.25) cannot sink below the lower bounds, which only catch an
  // ant lying on its back; so a too-high torso is forced here and the low bound is
  // raised above the standing height below.
  struct Case { const char* config; double z; bool done; };
  const Case cases[] = {{"ant_non_stationary_vel", 1.5, true},
                        {"ant_non_stationary_vel", 0.6, false},
                        {"ant_non_stationary_dir", 1.5, false},
                        {"ant_non_stationary_dir", 9.0, false},
                        {"ant_non_stationary_dir", 10.5, true}};
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.config) + " z " + std::to_string(c.z));
    Environment env(testConfig(c.config));
    env.reset(1);
    for (int k = 0; k < 10; ++k) ASSERT_FALSE(env.step(Eigen::VectorXd::Zero(kAct)).done);
    // Move the whole ant to height z with no velocity: one step barely changes it.
    env.sim().data()->qpos[2] = c.z;
    for (int i = 0; i < 14; ++i) env.sim().data()->qvel[i] = 0.0;
    const Transition& t = env.step(Eigen::VectorXd::Zero(kAct));
    EXPECT_EQ(t.done, c.done);
    EXPECT_FALSE(t.truncated);
    EXPECT_EQ(env.episodeOver(), c.done);
    if (c.done) {
      EXPECT_THROW(env.step(Eigen::VectorXd::Zero(kAct)), std::logic_error);
    }
  }
}

TEST(AntEnv, SettlingBelowARaisedLowBoundEndsTheEpisodeDone) {
  EnvConfig c = testConfig();
  c.healthy_z_range = {0.6, 1.0};  // the ant stands at about 0.55 m
  Environment env(c);
  env.reset(1);
  const Transition* t = nullptr;
  while (!env.episodeOver()) t = &env.step(Eigen::VectorXd::Zero(kAct));
  EXPECT_TRUE(t->done);
  EXPECT_FALSE(t->truncated);
  EXPECT_LT(env.sim().data()->qpos[2], 0.6);
  EXPECT_LT(t->step, 100);
}

TEST(AntEnv, HealthyRangeBoundsAreInclusive) {
  Environment env(testConfig());
  env.reset(1);
  mjData* d = env.sim().data();
  for (double z : {Ant::kDefaultZLow, Ant::kDefaultZHigh}) {
    d->qpos[2] = z;
    EXPECT_TRUE(env.robot().healthy(env.sim())) << z;
  }
  d->qpos[2] = std::nextafter(Ant::kDefaultZLow, 0.0);
  EXPECT_FALSE(env.robot().healthy(env.sim()));
  d->qpos[2] = 0.5;
  d->qvel[6] = std::nan("");
  EXPECT_FALSE(env.robot().healthy(env.sim())) << "a non-finite state is unhealthy";
}

TEST(AntEnv, TimeTriggerChangesTheTask) {
  robot_env_checks::expectTimeTriggerChangesTheTask(testConfig(), 5);
}

TEST(AntEnv, LocationTriggerFlipsTheDirectionAtLandmarks) {
  EnvConfig c = testConfig("ant_non_stationary_dir");
  c.trigger.mode = TriggerMode::Location;
  c.trigger.landmark_spacing = 0.5;
  c.trigger.landmark_jitter = 0.0;
  Environment env(c);
  env.reset(4, goalDirectionTask(1.0));
  EXPECT_EQ(env.step(Eigen::VectorXd::Zero(kAct)).task.params[0], 1.0);
  env.sim().data()->qpos[0] += 0.6;  // carry the torso past +0.5 m
  EXPECT_EQ(env.step(Eigen::VectorXd::Zero(kAct)).task.params[0], 1.0);
  EXPECT_EQ(env.step(Eigen::VectorXd::Zero(kAct)).task.params[0], -1.0);
  env.sim().data()->qpos[0] -= 1.2;  // and past -0.5 m
  env.step(Eigen::VectorXd::Zero(kAct));
  EXPECT_EQ(env.step(Eigen::VectorXd::Zero(kAct)).task.params[0], 1.0);
}

TEST(AntEnv, SameSeedSameTransitions) {
  robot_env_checks::expectSameSeedSameTransitions(testConfig(), testAction);
}

TEST(AntEnv, RandomPolicyRunsAThousandStepsWithoutDiverging) {
  for (const char* name : {"ant_non_stationary_vel", "ant_non_stationary_dir"}) {
    robot_env_checks::randomPolicyTerminals(name);
  }
}

}  // namespace
}  // namespace cemrl
