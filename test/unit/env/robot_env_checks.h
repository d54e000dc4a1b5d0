// Checks every robot environment passes (hopper, walker2d, ant): the shipped config
// loader, the time trigger, determinism, and a random policy that never diverges. Each
// robot's test file adds its own observation, reward and health checks.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "cemrl/env/environment.h"
#include "cemrl/io/config_reader.h"
#include "cemrl/config/cemrl_config.h"

namespace cemrl::robot_env_checks {

inline EnvConfig shipped(const std::string& name) {
  return EnvConfig::fromYaml(loadYamlFile(packageDir() + "/config/" + name + ".yaml")["env"]);
}

// The time trigger with a fixed interval: the task holds `interval` steps after the
// reset, changes on the next, holds again and changes again.
inline void expectTimeTriggerChangesTheTask(EnvConfig c, int interval) {
  c.trigger.mode = TriggerMode::Time;
  c.trigger.min_interval_steps = c.trigger.max_interval_steps = interval;
  Environment env(c);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env.actionDim());
  const Task first = env.reset(4).task;
  for (int k = 1; k <= interval; ++k) EXPECT_EQ(env.step(zero).task, first) << "step " << k;
  const Task second = env.step(zero).task;
  EXPECT_NE(second.params[0], first.params[0])
      << "the task must change after " << interval << " steps";
  for (int k = 1; k < interval; ++k) EXPECT_EQ(env.step(zero).task, second) << "step " << k;
  EXPECT_NE(env.step(zero).task.params[0], second.params[0]);
}

// Two environments on the same config and seed give the same transitions, episode after
// episode (task switches by time included); other seeds other starts.
inline void expectSameSeedSameTransitions(EnvConfig c,
                                          const std::function<Eigen::VectorXd(int)>& action) {
  c.trigger.mode = TriggerMode::Time;
  c.trigger.min_interval_steps = 3;
  c.trigger.max_interval_steps = 7;
  Environment a(c), b(c);
  for (uint64_t seed : {9u, 11u}) {
    EXPECT_EQ(a.reset(seed).next_state, b.reset(seed).next_state);
    for (int k = 0; !a.episodeOver(); ++k) {
      const Transition& ta = a.step(action(k));
      const Transition& tb = b.step(action(k));
      ASSERT_EQ(ta.next_state, tb.next_state) << "seed " << seed << " step " << k;
      ASSERT_EQ(ta.reward, tb.reward) << "seed " << seed << " step " << k;
      ASSERT_EQ(ta.task, tb.task) << "seed " << seed << " step " << k;
      ASSERT_EQ(ta.done, tb.done) << "seed " << seed << " step " << k;
      ASSERT_EQ(b.episodeOver(), a.episodeOver());
    }
  }
  const Eigen::VectorXd first_start = a.reset(1).next_state;
  EXPECT_NE(first_start, a.reset(2).next_state) << "different seeds, different starts";
}

// 1000 uniform random actions on a shipped config, resetting when an episode ends: every
// transition finite, bounded and not diverged. Returns how many episodes ended as
// terminals (unhealthy).
inline int randomPolicyTerminals(const std::string& config_name) {
  Environment env(shipped(config_name));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd action(env.actionDim());
  int episodes = 1, terminals = 0;
  env.reset(0);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 1000; ++k) {
    for (int i = 0; i < action.size(); ++i) action[i] = u(rng);
    const Transition& t = env.step(action);
    EXPECT_FALSE(t.diverged) << config_name << " step " << k;
    EXPECT_TRUE(t.next_state.allFinite()) << config_name << " step " << k;
    EXPECT_TRUE(std::isfinite(t.reward)) << config_name << " step " << k;
    EXPECT_LT(t.next_state.cwiseAbs().maxCoeff(), 1e3) << config_name << " step " << k;
    if (::testing::Test::HasFailure()) break;
    if (env.episodeOver()) {
      terminals += t.done ? 1 : 0;
      env.reset(episodes++);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: 1000 random steps in %d episodes (%d ended unhealthy), %.0f steps/s\n",
              config_name.c_str(), episodes, terminals, 1000 / seconds);
  return terminals;
}

}  // namespace cemrl::robot_env_checks
