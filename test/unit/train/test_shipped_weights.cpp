// What weights/ promises a user: every shipped model loads with the config next to it,
// and the walker2d model walks (its robot falls within a few dozen steps without it).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "cemrl/train/evaluator.h"

namespace cemrl {
namespace {

namespace fs = std::filesystem;

TEST(ShippedWeights, EveryModelLoadsWithTheConfigBesideIt) {
  int models = 0;
  for (const auto& entry : fs::directory_iterator(packageDir() + "/weights")) {
    if (!entry.is_directory()) continue;
    const std::string dir = entry.path().string();
    SCOPED_TRACE(dir);
    ASSERT_TRUE(fs::exists(dir + "/model.ckpt"));
    ASSERT_TRUE(fs::exists(dir + "/progress.csv")) << "the log that produced it";
    auto model = CemrlModel::load(dir + "/model.ckpt");
    const CemrlConfig beside = CemrlConfig::fromFile(dir + "/config.yaml");
    const CemrlConfig& own = model->config();
    EXPECT_EQ(beside.env.robot, own.env.robot);
    EXPECT_EQ(beside.env.episode_length, own.env.episode_length);
    EXPECT_EQ(beside.env.alive_bonus, own.env.alive_bonus);
    EXPECT_EQ(beside.env.observe_forward_position, own.env.observe_forward_position);
    EXPECT_EQ(beside.encoder.hidden, own.encoder.hidden);
    EXPECT_EQ(beside.encoder.num_classes, own.encoder.num_classes);
    EXPECT_EQ(beside.sac.hidden_sizes, own.sac.hidden_sizes);
    EXPECT_GT(model->env_steps, 100000u) << "a trained model, not a pipeline check";
    ++models;
  }
  EXPECT_GE(models, 4);
}

// Two test episodes of the deterministic policy: the walker must stay up for most of the
// 800 steps and walk forward once it had time to settle (at 392k training steps it lived
// 625 steps on average; it tracks its goal only loosely, 0.66 m/s off after settling, so
// the check is on walking, and the tracking error is printed).
TEST(ShippedWeights, WalkerWalks) {
  auto model = CemrlModel::load(packageDir() + "/weights/walker2d_non_stationary_vel/model.ckpt");
  ASSERT_EQ(model->config().env.robot, "walker2d");
  Evaluator evaluator(model->config(), *model);
  constexpr int kSettle = 150;  // ticks after an episode start or a goal change
  std::map<int, int> steps, since_change, settled;
  std::map<int, double> error, velocity, last_goal;
  evaluator.run(2, false, 1000000, [&](const EvalTick& tick) {
    const Transition& t = *tick.transition;
    if (t.reset) return;
    const int e = tick.episode;
    steps[e] = t.step;
    if (!last_goal.count(e) || last_goal[e] != t.task.params[0]) since_change[e] = 0;
    last_goal[e] = t.task.params[0];
    if (++since_change[e] > kSettle) {
      error[e] += std::abs(t.forward_velocity - t.task.params[0]);
      velocity[e] += t.forward_velocity;
      ++settled[e];
    }
  });
  ASSERT_EQ(steps.size(), 2u);
  for (const auto& [episode, n] : steps) {
    SCOPED_TRACE("episode " + std::to_string(episode));
    EXPECT_GE(n, 300) << "steps before it fell";
    ASSERT_GT(settled[episode], 100);
    const double mean_velocity = velocity[episode] / settled[episode];
    std::printf("episode %d: %d steps; over %d settled ticks mean velocity %.2f m/s, "
                "|v - goal| %.2f m/s\n",
                episode, n, settled[episode], mean_velocity, error[episode] / settled[episode]);
    EXPECT_GT(mean_velocity, 0.5) << "walks forward";
  }
}

}  // namespace
}  // namespace cemrl
