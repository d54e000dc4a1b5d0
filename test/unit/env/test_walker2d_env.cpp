// The walker2d environment: shipped configs, observation and reward against a mirrored
// raw mj_step loop, healthy-state termination, triggers, determinism, and a random
// policy that runs without diverging.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "cemrl/env/environment.h"
#include "cemrl/env/walker2d.h"
#include "robot_env_checks.h"
#include "cemrl/io/config_reader.h"
#include "cemrl/config/cemrl_config.h"

namespace cemrl {
namespace {

constexpr int kObs = 20;
constexpr int kAct = 6;
constexpr double kDt = 0.008;

using robot_env_checks::shipped;

// The non-stationary config with the trigger off and a short episode.
EnvConfig testConfig() {
  EnvConfig c = shipped("walker2d_non_stationary_vel");
  c.episode_length = 100;
  c.trigger.mode = TriggerMode::None;
  return c;
}

Eigen::VectorXd testAction(int step) {
  Eigen::VectorXd a(kAct);
  for (int i = 0; i < kAct; ++i) a[i] = 0.8 * std::sin(0.3 * step + i);
  return a;
}

int qposOf(const Environment& env, const char* joint) { return env.sim().qposAddress(joint); }

TEST(Walker2dEnv, ShippedConfigsSayTheRobotsSettings) {
  for (const char* name : {"walker2d_non_stationary_vel", "walker2d_stationary_vel"}) {
    SCOPED_TRACE(name);
    const EnvConfig c = shipped(name);
    EXPECT_EQ(c.robot, "walker2d");
    EXPECT_EQ(c.frame_skip, 4);
    EXPECT_DOUBLE_EQ(c.ctrl_cost_weight, 1e-3);
    // The released hopper's alive bonus is task_max_velocity: standing never pays < 0.
    EXPECT_DOUBLE_EQ(c.alive_bonus, c.tasks.high);
    EXPECT_DOUBLE_EQ(c.contact_cost_weight, 0.0);
    ASSERT_EQ(c.healthy_z_range.size(), 2u);
    EXPECT_DOUBLE_EQ(c.healthy_z_range[0], 0.8);
    EXPECT_DOUBLE_EQ(c.healthy_z_range[1], 2.0);
    EXPECT_DOUBLE_EQ(c.reset_noise_qpos, 0.005);
    EXPECT_DOUBLE_EQ(c.reset_noise_qvel, 0.005);
    EXPECT_EQ(c.reset_noise_qvel_distribution, NoiseDistribution::Uniform);
    EXPECT_EQ(c.tasks.family, TaskFamily::GoalVelocity);
    EXPECT_DOUBLE_EQ(c.tasks.low, 0.5);
    EXPECT_DOUBLE_EQ(c.tasks.high, 3.0);
    Environment env(c);
    EXPECT_EQ(env.observationDim(), kObs);
    EXPECT_EQ(env.actionDim(), kAct);
    EXPECT_NEAR(env.dt(), kDt, 1e-15);
    const CemrlConfig full = CemrlConfig::fromFile(packageDir() + "/config/" + name + ".yaml");
    EXPECT_EQ(full.encoder.num_classes, 1);
    EXPECT_EQ(full.encoder.input_dim, 2 * kObs + kAct + 1);
    EXPECT_EQ(full.sac.obs_dim, kObs);
  }
  EXPECT_EQ(shipped("walker2d_non_stationary_vel").episode_length, 800);
  EXPECT_EQ(shipped("walker2d_non_stationary_vel").trigger.mode, TriggerMode::Location);
  EXPECT_EQ(shipped("walker2d_stationary_vel").episode_length, 200);
  EXPECT_EQ(shipped("walker2d_stationary_vel").trigger.mode, TriggerMode::None);
}

TEST(Walker2dEnv, ObservationIsQposWithoutRootxTorsoPositionQvel) {
  Environment env(testConfig());
  env.reset(3);
  const Transition& t = env.step(testAction(0));
  const mjData* d = env.sim().data();
  const int torso = env.sim().bodyId("torso");
  ASSERT_EQ(t.next_state.size(), kObs);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(t.next_state[i], d->qpos[i + 1]) << "qpos " << i + 1;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(t.next_state[8 + i], d->xpos[3 * torso + i]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(t.next_state[11 + i], d->qvel[i]) << "qvel " << i;
  EXPECT_EQ(env.robot().actuatedJoints().size(), 6u);
  EXPECT_EQ(env.robot().baseBody(), "torso");
}

TEST(Walker2dEnv, ResetNoiseIsUniformWithinBounds) {
  Environment env(testConfig());
  const mjModel* m = env.sim().model();
  double largest_qvel = 0.0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed);
    for (int i = 0; i < m->nq; ++i) {
      EXPECT_LE(std::abs(env.sim().data()->qpos[i] - m->qpos0[i]), 0.005 + 1e-15);
    }
    for (int i = 0; i < m->nv; ++i) {
      EXPECT_LE(std::abs(env.sim().data()->qvel[i]), 0.005 + 1e-15);
      largest_qvel = std::max(largest_qvel, std::abs(env.sim().data()->qvel[i]));
    }
  }
  EXPECT_GT(largest_qvel, 0.004) << "qvel noise must fill U(-0.005, 0.005)";
}

TEST(Walker2dEnv, StepIsFourRawRk4StepsAndRewardMatchesHandComputation) {
  Environment env(testConfig());
  env.reset(5, goalVelocityTask(1.5));
  const mjModel* m = env.sim().model();
  mjData* raw = mj_makeData(m);
  const mjData* d = env.sim().data();
  for (int k = 0; k < 30; ++k) {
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
    EXPECT_NEAR(t.reward, -std::abs(v - 1.5) + env.config().alive_bonus - 1e-3 * a.squaredNorm(),
                1e-9)
        << "step " << k;
    const double z = raw->qpos[1], angle = raw->qpos[2];
    const bool healthy = z > 0.8 && z < 2.0 && angle > -1.0 && angle < 1.0;
    EXPECT_EQ(t.done, !healthy) << "step " << k;
    if (env.episodeOver()) break;
  }
  mj_deleteData(raw);
}

TEST(Walker2dEnv, UnhealthyStateEndsTheEpisodeAsATerminal) {
  struct Case { const char* what; const char* joint; double value; };
  const Case cases[] = {{"torso low", "rootz", 0.5},
                        {"torso high", "rootz", 2.5},
                        {"leaning forward", "rooty", 1.3},
                        {"leaning back", "rooty", -1.3}};
  Environment env(testConfig());
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    env.reset(1);
    EXPECT_FALSE(env.step(Eigen::VectorXd::Zero(kAct)).done) << "standing is healthy";
    env.sim().data()->qpos[qposOf(env, c.joint)] = c.value;
    const Transition& t = env.step(Eigen::VectorXd::Zero(kAct));
    EXPECT_TRUE(t.done);
    EXPECT_FALSE(t.truncated);
    EXPECT_FALSE(t.diverged);
    EXPECT_EQ(t.step, 2);
    EXPECT_TRUE(env.episodeOver());
    EXPECT_NEAR(t.reward,
                -std::abs(t.forward_velocity - t.task.params[0]) + env.config().alive_bonus, 1e-12)
        << "the terminal step still earns the alive bonus";
    EXPECT_THROW(env.step(Eigen::VectorXd::Zero(kAct)), std::logic_error);
  }
}

TEST(Walker2dEnv, HealthyRangeComesFromTheConfig) {
  EnvConfig c = testConfig();
  c.healthy_z_range = {0.3, 2.0};
  Environment env(c);
  EXPECT_DOUBLE_EQ(env.robot().healthyZLow(), 0.3);
  env.reset(1);
  env.sim().data()->qpos[qposOf(env, "rootz")] = 0.5;
  EXPECT_FALSE(env.step(Eigen::VectorXd::Zero(kAct)).done) << "0.5 m is healthy with [0.3, 2]";
  c.healthy_z_range = {2.0, 0.3};
  EXPECT_THROW(Environment bad(c), std::invalid_argument);
  c.healthy_z_range.clear();
  Environment defaults(c);
  EXPECT_DOUBLE_EQ(defaults.robot().healthyZLow(), Walker2d::kDefaultZLow);
  EXPECT_DOUBLE_EQ(defaults.robot().healthyZHigh(), Walker2d::kDefaultZHigh);
}

TEST(Walker2dEnv, WithoutControlTheWalkerFallsAndTheEpisodeEndsDone) {
  EnvConfig c = testConfig();
  c.episode_length = 800;
  Environment env(c);
  env.reset(2);
  const Transition* t = nullptr;
  while (!env.episodeOver()) t = &env.step(Eigen::VectorXd::Zero(kAct));
  EXPECT_TRUE(t->done);
  EXPECT_FALSE(t->truncated);
  EXPECT_LT(t->step, 800);
  EXPECT_GT(t->step, 20) << "the walker starts upright and needs time to fall";
}

TEST(Walker2dEnv, TimeTriggerChangesTheTask) {
  robot_env_checks::expectTimeTriggerChangesTheTask(testConfig(), 5);
}

TEST(Walker2dEnv, LocationTriggerChangesTheTaskAtLandmarks) {
  EnvConfig c = testConfig();
  c.trigger.mode = TriggerMode::Location;
  c.trigger.landmark_spacing = 0.5;
  c.trigger.landmark_jitter = 0.0;
  Environment env(c);
  const Task first = env.reset(4).task;
  EXPECT_EQ(env.step(Eigen::VectorXd::Zero(kAct)).task, first);
  // Carry the walker past the landmark at +0.5 m (the planar model is translation
  // invariant along x), then past the one at -0.5 m.
  env.sim().data()->qpos[qposOf(env, "rootx")] += 0.6;
  const Transition& passed = env.step(Eigen::VectorXd::Zero(kAct));
  EXPECT_GT(passed.forward_position, 0.5);
  EXPECT_EQ(passed.task, first) << "the step that passes the landmark keeps its task";
  const Task second = env.step(Eigen::VectorXd::Zero(kAct)).task;
  EXPECT_NE(second.params[0], first.params[0]);
  EXPECT_NEAR(env.trigger().nextPositiveLandmark(), 1.0, 1e-12);
  env.sim().data()->qpos[qposOf(env, "rootx")] -= 1.2;
  env.step(Eigen::VectorXd::Zero(kAct));
  EXPECT_NE(env.step(Eigen::VectorXd::Zero(kAct)).task.params[0], second.params[0]);
  EXPECT_FALSE(env.lastTransition().done);
}

TEST(Walker2dEnv, SameSeedSameTransitions) {
  robot_env_checks::expectSameSeedSameTransitions(testConfig(), testAction);
}

TEST(Walker2dEnv, RandomPolicyRunsAThousandStepsWithoutDiverging) {
  EXPECT_GT(robot_env_checks::randomPolicyTerminals("walker2d_non_stationary_vel"), 0)
      << "a random walker falls";
}

void expectConfigError(const std::string& text, const std::string& mentions) {
  try {
    EnvConfig::fromYaml(YAML::Load(text)["env"]);
    FAIL() << "accepted: " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
  }
}

TEST(Walker2dEnv, BadRobotSettingsFailNamingTheKey) {
  expectConfigError("env: {healthy_z_range: [0.8]}", "healthy_z_range");
  expectConfigError("env: {healthy_z_range: [2.0, 0.8]}", "healthy_z_range");
  expectConfigError("env: {healthy_z_range: high}", "healthy_z_range");
  expectConfigError("env: {alive_bonus: .nan}", "alive_bonus");
  expectConfigError("env: {contact_cost_weight: -1}", "contact_cost_weight");
  expectConfigError("env: {direction_reward_weight: 0}", "direction_reward_weight");
  expectConfigError("env: {reset_noise: {qvel_distribution: gaussian}}", "qvel_distribution");
  const EnvConfig c = EnvConfig::fromYaml(YAML::Load(
      "env: {robot: walker2d, healthy_z_range: [0.5, .inf], reset_noise: {qvel_distribution: uniform}}")["env"]);
  EXPECT_TRUE(std::isinf(c.healthy_z_range[1]));
  EXPECT_EQ(c.reset_noise_qvel_distribution, NoiseDistribution::Uniform);
  EXPECT_EQ(EnvConfig{}.reset_noise_qvel_distribution, NoiseDistribution::Normal)
      << "the half-cheetah's default stays N(0, 1)";
}

TEST(Walker2dEnv, HealthyRangeIsRefusedForTheHalfCheetah) {
  EnvConfig c;  // half_cheetah
  c.healthy_z_range = {0.2, 1.0};
  try {
    Environment env(c);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("half_cheetah"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cemrl
