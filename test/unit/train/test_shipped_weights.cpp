// What weights/ promises a user: every shipped model loads with the config next to it,
// the demo cheetah holds the goals it is switched to, the walker2d model walks and the
// hopper hops (both robots fall within a few dozen steps without them), the direction
// cheetah keeps one class per direction, and the continual-direction cheetah turns back
// at its landmark.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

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
  EXPECT_GE(models, 6);
}

struct EpisodeStats {
  int steps = 0;           // before it fell, or the episode's length
  int settled = 0;         // ticks more than kSettle after an episode start or a goal change
  double velocity = 0.0;   // m/s, mean over the settled ticks
  double error = 0.0;      // m/s, mean |v - goal| over the settled ticks
};

constexpr int kSettle = 150;

// Test episodes of a shipped velocity model's deterministic policy with its online belief.
std::vector<EpisodeStats> runEpisodes(const std::string& name, int episodes) {
  auto model = CemrlModel::load(packageDir() + "/weights/" + name + "/model.ckpt");
  Evaluator evaluator(model->config(), *model);
  std::map<int, EpisodeStats> stats;
  std::map<int, int> since_change;
  std::map<int, double> last_goal;
  evaluator.run(episodes, false, kDefaultEvalSeed, [&](const EvalTick& tick) {
    const Transition& t = *tick.transition;
    if (t.reset) return;
    const int e = tick.episode;
    EpisodeStats& s = stats[e];
    s.steps = t.step;
    if (!last_goal.count(e) || last_goal[e] != t.task.params[0]) since_change[e] = 0;
    last_goal[e] = t.task.params[0];
    if (++since_change[e] > kSettle) {
      s.error += std::abs(t.forward_velocity - t.task.params[0]);
      s.velocity += t.forward_velocity;
      ++s.settled;
    }
  });
  std::vector<EpisodeStats> out;
  for (auto& [episode, s] : stats) {
    if (s.settled > 0) {
      s.velocity /= s.settled;
      s.error /= s.settled;
    }
    std::printf("%s episode %d: %d steps; over %d settled ticks mean velocity %.2f m/s, "
                "|v - goal| %.2f m/s\n",
                name.c_str(), episode, s.steps, s.settled, s.velocity, s.error);
    out.push_back(s);
  }
  return out;
}

// Two test episodes: the robot must stay up for min_steps and move forward faster than
// min_velocity once it had time to settle.
void expectStaysUpAndMovesForward(const std::string& name, int min_steps, double min_velocity) {
  const auto episodes = runEpisodes(name, 2);
  ASSERT_EQ(episodes.size(), 2u);
  for (const EpisodeStats& s : episodes) {
    EXPECT_GE(s.steps, min_steps) << "steps before it fell";
    ASSERT_GT(s.settled, 100);
    EXPECT_GT(s.velocity, min_velocity) << "mean forward velocity after settling";
  }
}

// The demo's promise: after each goal change inside an episode the cheetah gets to the
// goal and stays there, not just touches it once. The shipped model holds 99.8 % of
// these ticks; one shipped before it (96.1 %) stalled 0.3 m/s below goals of 1.0-1.4 m/s
// after a third of the changes to them.
TEST(ShippedWeights, DemoCheetahHoldsItsGoalsAfterChanges) {
  auto model = CemrlModel::load(packageDir() + "/weights/cheetah_non_stationary_vel/model.ckpt");
  Evaluator evaluator(model->config(), *model);
  const EvalStats s = evaluator.run(10, true, kDefaultEvalSeed);
  std::printf("10 test episodes with changes: return %.1f, |v - goal| %.3f m/s after settling, "
              "%.1f%% of those ticks within %.1f m/s, %d goals, %.0f%% reached\n",
              s.mean_return, s.velocity_error, 100 * s.within_fraction,
              model->config().eval.tolerance, s.changes, 100 * s.settled_fraction);
  EXPECT_GT(s.changes, 3) << "episodes with goal changes inside";
  EXPECT_LT(s.velocity_error, 0.15);
  EXPECT_GE(s.within_fraction, 0.98);
  EXPECT_LE(s.within_fraction, 1.0);
  EXPECT_GE(s.settled_fraction, 0.9);
}

// At 392k training steps the walker lived 625 of 800 steps on average; it tracks its goal
// only loosely (0.66 m/s off after settling), so the check is on walking, and the tracking
// error is printed.
TEST(ShippedWeights, WalkerWalks) {
  expectStaysUpAndMovesForward("walker2d_non_stationary_vel", 300, 0.5);
}

// At 446k training steps the hopper lived 655 of 800 steps on average but hops slowly,
// 0.4-1.5 m/s whatever the goal (1.4 m/s off after settling): the check is on hopping.
TEST(ShippedWeights, HopperHops) {
  expectStaysUpAndMovesForward("hopper_non_stationary_vel", 300, 0.2);
}

// The continual-direction cheetah: every episode starts forward and only passing the
// landmark ahead reveals the backward task, which training met only that way. With the
// env's own trigger the model must run forward, turn at the landmark and run backward,
// and the belief must tell the two directions apart. At 147k training steps: +4.40 m/s
// forward and -4.66 m/s backward over these two episodes.
TEST(ShippedWeights, ContinualCheetahTurnsBackAtTheLandmark) {
  auto model = CemrlModel::load(packageDir() + "/weights/cheetah_continual_dir/model.ckpt");
  const CemrlConfig& config = model->config();
  ASSERT_EQ(config.env.trigger.mode, TriggerMode::Location);
  Evaluator evaluator(config, *model);
  constexpr int kTurn = 40;  // ticks after a flip that may still go the old way
  ASSERT_EQ(config.eval.exclude_after_change, kTurn) << "the class statistics' settling";
  struct Side { double velocity = 0; int ticks = 0; };
  std::map<double, Side> sides;  // by direction, over both episodes
  std::map<int, int> since_flip;
  std::map<int, double> direction;
  const EvalStats s = evaluator.run(2, config.env.trigger, kDefaultEvalSeed, [&](const EvalTick& tick) {
    const Transition& t = *tick.transition;
    if (t.reset) return;
    const int e = tick.episode;
    if (!direction.count(e) || direction[e] != t.task.params[0]) since_flip[e] = 0;
    direction[e] = t.task.params[0];
    if (++since_flip[e] <= kTurn) return;
    Side& side = sides[t.task.params[0]];
    side.velocity += t.forward_velocity;
    ++side.ticks;
  });
  ASSERT_EQ(sides.size(), 2u) << "both directions met: the landmark was reached";
  const Side& backward = sides.at(-1.0);
  const Side& forward = sides.at(+1.0);
  ASSERT_GT(backward.ticks, 100);
  ASSERT_GT(forward.ticks, 100);
  std::printf("forward %.2f m/s over %d ticks, backward %.2f m/s over %d ticks\n",
              forward.velocity / forward.ticks, forward.ticks,
              backward.velocity / backward.ticks, backward.ticks);
  EXPECT_GT(forward.velocity / forward.ticks, 1.0);
  EXPECT_LT(backward.velocity / backward.ticks, -1.0);
  // Each direction has a class of its own that the belief names on most of its ticks.
  ASSERT_EQ(s.directions, (std::vector<double>{-1.0, 1.0}));
  EXPECT_TRUE(s.classes_separated);
  EXPECT_GT(s.direction_class_share[0], 0.8);
  EXPECT_GT(s.direction_class_share[1], 0.8);
}

// The direction cheetah's belief: with flips inside episodes, backward and forward each
// keep one class of their own (the model shipped before ran both on one class, with 97 %
// of ticks on "their" class: the share alone does not show it). The shipped model puts
// 97.9 % of the settled ticks of 100 test episodes on their direction's class (backward
// 100 %, forward 95.8 %), 97.3 % of these four's forward ones.
TEST(ShippedWeights, DirectionCheetahKeepsOneClassPerDirection) {
  auto model = CemrlModel::load(packageDir() + "/weights/cheetah_non_stationary_dir/model.ckpt");
  Evaluator evaluator(model->config(), *model);
  const EvalStats s = evaluator.run(4, true, kDefaultEvalSeed);
  ASSERT_EQ(s.directions, (std::vector<double>{-1.0, 1.0}));
  std::printf("4 test episodes with flips: return %.1f; backward on class %d (%.1f%%), forward "
              "on class %d (%.1f%%)\n",
              s.mean_return, s.direction_class[0], 100 * s.direction_class_share[0],
              s.direction_class[1], 100 * s.direction_class_share[1]);
  EXPECT_TRUE(s.classes_separated);
  EXPECT_GE(s.class_accuracy, 0.95);
  EXPECT_GT(s.mean_return, 1500.0) << "it runs the way it believes";
}

}  // namespace
}  // namespace cemrl
