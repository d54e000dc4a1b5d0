// The hopper environment: shipped configs, observation and reward against a mirrored
// raw mj_step loop, healthy-state termination, triggers, determinism, and a random
// policy that runs without diverging.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "cemrl/env/environment.h"
#include "cemrl/env/hopper.h"
#include "robot_env_checks.h"
#include "cemrl/io/config_reader.h"
#include "cemrl/config/cemrl_config.h"

namespace cemrl {
namespace {

constexpr int kObs = 14;
constexpr int kAct = 3;
constexpr double kDt = 0.008;

using robot_env_checks::shipped;

EnvConfig testConfig() {
  EnvConfig c = shipped("hopper_non_stationary_vel");
  c.episode_length = 100;
  c.trigger.mode = TriggerMode::None;
  return c;
}

Eigen::VectorXd testAction(int step) {
  Eigen::VectorXd a(kAct);
  for (int i = 0; i < kAct; ++i) a[i] = 0.5 * std::sin(0.3 * step + i);
  return a;
}

int qposOf(const Environment& env, const char* joint) { return env.sim().qposAddress(joint); }
int dofOf(const Environment& env, const char* joint) { return env.sim().dofAddress(joint); }

// The classic hopper's check, written out independently of the robot class.
bool handHealthy(const mjModel* m, const mjData* d) {
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) return false;
    if (i >= 2 && !(std::abs(d->qpos[i]) < 100)) return false;
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i]) || !(std::abs(d->qvel[i]) < 100)) return false;
  }
  return d->qpos[1] > 0.7 && std::abs(d->qpos[2]) < 0.2;
}

TEST(HopperEnv, ShippedConfigsSayTheRobotsSettings) {
  for (const char* name : {"hopper_non_stationary_vel", "hopper_stationary_vel"}) {
    SCOPED_TRACE(name);
    const EnvConfig c = shipped(name);
    EXPECT_EQ(c.robot, "hopper");
    EXPECT_EQ(c.frame_skip, 4);
    EXPECT_DOUBLE_EQ(c.ctrl_cost_weight, 1e-3);
    // The released hopper's alive bonus is task_max_velocity: standing never pays < 0.
    EXPECT_DOUBLE_EQ(c.alive_bonus, c.tasks.high);
    EXPECT_DOUBLE_EQ(c.contact_cost_weight, 0.0);
    ASSERT_EQ(c.healthy_z_range.size(), 2u);
    EXPECT_DOUBLE_EQ(c.healthy_z_range[0], 0.7);
    EXPECT_TRUE(std::isinf(c.healthy_z_range[1]) && c.healthy_z_range[1] > 0);
    EXPECT_TRUE(c.terminate_when_unhealthy) << "healthy-state termination (docs/training.md)";
    EXPECT_DOUBLE_EQ(c.reset_noise_qpos, 0.005);
    EXPECT_DOUBLE_EQ(c.reset_noise_qvel, 0.005);
    EXPECT_EQ(c.reset_noise_qvel_distribution, NoiseDistribution::Uniform);
    EXPECT_DOUBLE_EQ(c.tasks.low, 0.5);
    EXPECT_DOUBLE_EQ(c.tasks.high, 3.0);
    Environment env(c);
    EXPECT_EQ(env.observationDim(), kObs);
    EXPECT_EQ(env.actionDim(), kAct);
    EXPECT_NEAR(env.dt(), kDt, 1e-15);
    const CemrlConfig full = CemrlConfig::fromFile(packageDir() + "/config/" + name + ".yaml");
    EXPECT_EQ(full.encoder.num_classes, 1);
    EXPECT_EQ(full.sac.obs_dim, kObs);
  }
  EXPECT_EQ(shipped("hopper_non_stationary_vel").episode_length, 800);
  EXPECT_EQ(shipped("hopper_non_stationary_vel").trigger.mode, TriggerMode::Location);
  EXPECT_EQ(shipped("hopper_stationary_vel").episode_length, 200);
  EXPECT_EQ(shipped("hopper_stationary_vel").trigger.mode, TriggerMode::None);
}

TEST(HopperEnv, ObservationIsQposWithoutRootxTorsoPositionQvel) {
  Environment env(testConfig());
  env.reset(3);
  const Transition& t = env.step(testAction(0));
  const mjData* d = env.sim().data();
  const int torso = env.sim().bodyId("torso");
  ASSERT_EQ(t.next_state.size(), kObs);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(t.next_state[i], d->qpos[i + 1]) << "qpos " << i + 1;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(t.next_state[5 + i], d->xpos[3 * torso + i]);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(t.next_state[8 + i], d->qvel[i]) << "qvel " << i;
}

TEST(HopperEnv, ResetNoiseIsUniformWithinBounds) {
  Environment env(testConfig());
  const mjModel* m = env.sim().model();
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed);
    for (int i = 0; i < m->nq; ++i) {
      EXPECT_LE(std::abs(env.sim().data()->qpos[i] - m->qpos0[i]), 0.005 + 1e-15);
    }
    for (int i = 0; i < m->nv; ++i) EXPECT_LE(std::abs(env.sim().data()->qvel[i]), 0.005 + 1e-15);
  }
}

TEST(HopperEnv, StepIsFourRawRk4StepsAndRewardMatchesHandComputation) {
  Environment env(testConfig());
  env.reset(5, goalVelocityTask(0.8));
  const mjModel* m = env.sim().model();
  mjData* raw = mj_makeData(m);
  const mjData* d = env.sim().data();
  int steps = 0;
  for (int k = 0; k < 60 && !env.episodeOver(); ++k, ++steps) {
    raw->time = d->time;
    for (int i = 0; i < m->nq; ++i) raw->qpos[i] = d->qpos[i];
    for (int i = 0; i < m->nv; ++i) raw->qvel[i] = d->qvel[i];
    for (int i = 0; i < m->nv; ++i) raw->qacc_warmstart[i] = d->qacc_warmstart[i];
    const Eigen::VectorXd a = testAction(k);
    for (int i = 0; i < kAct; ++i) raw->ctrl[i] = a[i];
    const double x_before = raw->qpos[0];
    for (int s = 0; s < 4; ++s) mj_step(m, raw);

    const Transition& t = env.step(a);
    for (int i = 0; i < m->nq; ++i) ASSERT_NEAR(d->qpos[i], raw->qpos[i], 1e-12) << "qpos " << i;
    const double v = (raw->qpos[0] - x_before) / kDt;
    EXPECT_NEAR(t.forward_velocity, v, 1e-9);
    EXPECT_NEAR(t.reward, -std::abs(v - 0.8) + env.config().alive_bonus - 1e-3 * a.squaredNorm(),
                1e-9)
        << "step " << k;
    EXPECT_EQ(t.done, !handHealthy(m, raw)) << "step " << k;
  }
  EXPECT_GT(steps, 5);
  mj_deleteData(raw);
}

TEST(HopperEnv, HealthCheckFollowsTheFacts) {
  Environment env(testConfig());
  env.reset(1);
  mjData* d = env.sim().data();
  const Robot& robot = env.robot();
  EXPECT_TRUE(robot.hasHealthCheck());
  EXPECT_TRUE(robot.healthy(env.sim())) << "standing is healthy";
  struct Case { const char* what; bool qvel; const char* joint; double value; };
  const Case unhealthy[] = {{"torso low", false, "rootz", 0.65},
                            {"leaning", false, "rooty", 0.25},
                            {"leaning back", false, "rooty", -0.25},
                            {"fast joint", true, "leg_joint", 150.0},
                            {"fast forward", true, "rootx", -120.0},
                            {"NaN", true, "foot_joint", std::nan("")}};
  for (const auto& c : unhealthy) {
    double* slot = c.qvel ? &d->qvel[dofOf(env, c.joint)] : &d->qpos[qposOf(env, c.joint)];
    const double saved = *slot;
    *slot = c.value;
    EXPECT_FALSE(robot.healthy(env.sim())) << c.what;
    EXPECT_EQ(robot.healthy(env.sim()), handHealthy(env.sim().model(), d)) << c.what;
    *slot = saved;
  }
  // rootx and rootz positions are outside s[2:]: far away or high up is still healthy.
  d->qpos[qposOf(env, "rootx")] = 500.0;
  d->qpos[qposOf(env, "rootz")] = 150.0;
  EXPECT_TRUE(robot.healthy(env.sim()));
}

TEST(HopperEnv, UnhealthyStateEndsTheEpisodeAsATerminal) {
  Environment env(testConfig());
  env.reset(1);
  EXPECT_FALSE(env.step(Eigen::VectorXd::Zero(kAct)).done);
  env.sim().data()->qpos[qposOf(env, "rootz")] = 0.6;  // torso low
  const Transition& t = env.step(Eigen::VectorXd::Zero(kAct));
  EXPECT_TRUE(t.done);
  EXPECT_FALSE(t.truncated);
  EXPECT_FALSE(t.diverged);
  EXPECT_TRUE(env.episodeOver());
  EXPECT_THROW(env.step(Eigen::VectorXd::Zero(kAct)), std::logic_error);
  EXPECT_FALSE(env.reset(2).done);
  EXPECT_FALSE(env.episodeOver());
}

// The released env classes' default: the hopper left without control tips over, and
// its episode still runs to the time limit; no step it spends fallen earns the bonus.
TEST(HopperEnv, WithoutTerminationAFallenHopperGoesOnWithoutTheAliveBonus) {
  EnvConfig c = testConfig();
  c.terminate_when_unhealthy = false;
  c.episode_length = 400;
  Environment env(c);
  env.reset(2, goalVelocityTask(0.8));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(kAct);
  int healthy_steps = 0, unhealthy_steps = 0;
  while (!env.episodeOver()) {
    const Transition& t = env.step(zero);
    const bool healthy = handHealthy(env.sim().model(), env.sim().data());
    EXPECT_FALSE(t.done) << "step " << t.step;
    EXPECT_NEAR(t.reward, -std::abs(t.forward_velocity - 0.8) + (healthy ? c.alive_bonus : 0.0), 1e-9)
        << "step " << t.step;
    EXPECT_EQ(t.truncated, t.step == 400);
    (healthy ? healthy_steps : unhealthy_steps)++;
  }
  EXPECT_EQ(healthy_steps + unhealthy_steps, 400) << "only the time limit ends the episode";
  EXPECT_GT(healthy_steps, 0);
  EXPECT_GT(unhealthy_steps, 100) << "the hopper lies on the floor for most of it";
}

TEST(HopperEnv, WithoutControlTheHopperTipsOverAndTheEpisodeEndsDone) {
  EnvConfig c = testConfig();
  c.episode_length = 800;
  Environment env(c);
  env.reset(2);
  const Transition* t = nullptr;
  while (!env.episodeOver()) t = &env.step(Eigen::VectorXd::Zero(kAct));
  EXPECT_TRUE(t->done);
  EXPECT_FALSE(t->truncated);
  EXPECT_LT(t->step, 800);
}

TEST(HopperEnv, TimeTriggerChangesTheTask) {
  robot_env_checks::expectTimeTriggerChangesTheTask(testConfig(), 4);
}

TEST(HopperEnv, LocationTriggerChangesTheTaskAtLandmarks) {
  EnvConfig c = testConfig();
  c.trigger.mode = TriggerMode::Location;
  c.trigger.landmark_spacing = 0.5;
  c.trigger.landmark_jitter = 0.0;
  Environment env(c);
  const Task first = env.reset(4).task;
  EXPECT_EQ(env.step(Eigen::VectorXd::Zero(kAct)).task, first);
  env.sim().data()->qpos[qposOf(env, "rootx")] += 0.6;
  EXPECT_EQ(env.step(Eigen::VectorXd::Zero(kAct)).task, first);
  const Task second = env.step(Eigen::VectorXd::Zero(kAct)).task;
  EXPECT_NE(second.params[0], first.params[0]);
  env.sim().data()->qpos[qposOf(env, "rootx")] -= 1.2;
  env.step(Eigen::VectorXd::Zero(kAct));
  EXPECT_NE(env.step(Eigen::VectorXd::Zero(kAct)).task.params[0], second.params[0]);
}

TEST(HopperEnv, SameSeedSameTransitions) {
  robot_env_checks::expectSameSeedSameTransitions(testConfig(), testAction);
}

TEST(HopperEnv, RandomPolicyRunsAThousandStepsWithoutDiverging) {
  EXPECT_GT(robot_env_checks::randomPolicyTerminals("hopper_non_stationary_vel"), 0)
      << "a random hopper falls";
}

}  // namespace
}  // namespace cemrl
