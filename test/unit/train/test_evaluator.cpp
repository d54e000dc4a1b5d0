// Evaluator's acting: the deterministic policy by default, samples of the policy with
// setStochastic (cemrl_eval --stochastic), seeded by run()'s seed; the task set its
// episodes draw from (cemrl_eval --tasks); and, for direction tasks with several
// classes, which class each direction takes once settled.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cemrl/env/task_set.h"
#include "cemrl/train/cemrl_trainer.h"
#include "cemrl/train/evaluator.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

std::vector<double> actions(Evaluator& evaluator, uint64_t seed) {
  std::vector<double> out;
  evaluator.run(2, true, seed, [&](const EvalTick& tick) {
    const Eigen::VectorXd& a = tick.transition->action;
    out.insert(out.end(), a.data(), a.data() + a.size());
  });
  return out;
}

TEST(Evaluator, StochasticActingSamplesThePolicyWithTheRunsSeed) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  const std::string dir = testing::TempDir() + "cemrl_evaluator_stochastic";
  std::filesystem::remove_all(dir);
  CemrlTrainer trainer(config, dir);
  trainer.runEpoch();
  Evaluator evaluator(config, trainer.model());

  const std::vector<double> mean = actions(evaluator, 5);
  ASSERT_FALSE(mean.empty());
  EXPECT_EQ(actions(evaluator, 5), mean) << "the deterministic policy repeats";

  evaluator.setStochastic(true);
  const std::vector<double> sampled = actions(evaluator, 5);
  EXPECT_EQ(sampled.size(), mean.size());
  EXPECT_NE(sampled, mean) << "samples, not the mean";
  EXPECT_EQ(actions(evaluator, 5), sampled) << "the same seed, the same samples";
  for (double a : sampled) {
    ASSERT_GE(a, -1.0);
    ASSERT_LE(a, 1.0);
  }

  evaluator.setStochastic(false);
  EXPECT_EQ(actions(evaluator, 5), mean) << "back to the mean, unaffected by the samples";
}

std::set<double> goals(const std::vector<Task>& tasks) {
  std::set<double> out;
  for (const Task& t : tasks) out.insert(t.params[0]);
  return out;
}

TEST(Evaluator, DrawsFromTheTestTasksUnlessToldTheTrainingTasks) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  const std::string dir = testing::TempDir() + "cemrl_evaluator_split";
  std::filesystem::remove_all(dir);
  CemrlTrainer trainer(config, dir);
  Evaluator evaluator(config, trainer.model());
  const TaskSet tasks(config.env.tasks);
  auto seen = [&] {
    std::set<double> out;
    evaluator.run(4, true, 9,
                  [&](const EvalTick& tick) { out.insert(tick.transition->task.params[0]); });
    return out;
  };
  auto inside = [](const std::set<double>& a, const std::set<double>& b) {
    return std::includes(b.begin(), b.end(), a.begin(), a.end());
  };
  const std::set<double> test = goals(tasks.tasks(TaskSplit::Test));
  const std::set<double> train = goals(tasks.tasks(TaskSplit::Train));
  const std::set<double> by_default = seen();
  EXPECT_GT(by_default.size(), 1u) << "switches inside episodes: several goals";
  EXPECT_TRUE(inside(by_default, test));
  EXPECT_FALSE(inside(by_default, train));

  evaluator.setTaskSplit(TaskSplit::Train);
  const std::set<double> on_train = seen();
  EXPECT_GT(on_train.size(), 1u);
  EXPECT_TRUE(inside(on_train, train));
  EXPECT_FALSE(inside(on_train, test));
}

// The class statistics against a count of the same ticks made here: per direction the
// likeliest class of the ticks past exclude_after_change since the last start or flip.
TEST(Evaluator, ReportsTheClassEachDirectionTakesAfterSettling) {
  CemrlConfig config = tinyDirectionConfig();
  const std::string dir = testing::TempDir() + "cemrl_evaluator_classes";
  std::filesystem::remove_all(dir);
  CemrlTrainer trainer(config, dir);
  trainer.runEpoch();
  Evaluator evaluator(config, trainer.model());

  std::map<double, std::map<int, long>> counted;
  std::map<int, double> direction;
  std::map<int, int> since;
  int flips = 0;
  const EvalStats s = evaluator.run(6, true, 3, [&](const EvalTick& tick) {
    const int e = tick.episode;
    const double d = tick.transition->task.params[0];
    if (!direction.count(e) || direction[e] != d) since[e] = 0;
    direction[e] = d;
    if (++since[e] > config.eval.exclude_after_change) ++counted[d][tick.belief->most_likely_class];
    if (since[e] == 1 && tick.transition->step > 1) ++flips;
  });
  EXPECT_GE(flips, 6);
  ASSERT_EQ(counted.size(), 2u) << "both directions";
  ASSERT_EQ(s.directions, (std::vector<double>{-1.0, 1.0}));
  long on_class = 0, total = 0;
  std::set<int> classes;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& counts = counted[s.directions[i]];
    long ticks = 0, top = 0;
    int top_class = -1;
    for (const auto& [k, n] : counts) {
      ticks += n;
      if (n > top) top = n, top_class = k;
    }
    EXPECT_EQ(s.direction_class[i], top_class);
    EXPECT_DOUBLE_EQ(s.direction_class_share[i], double(top) / ticks);
    classes.insert(top_class);
    on_class += top;
    total += ticks;
  }
  EXPECT_DOUBLE_EQ(s.class_accuracy, double(on_class) / total);
  EXPECT_EQ(s.classes_separated, classes.size() == 2);

  // Velocity tasks and one-class models get no class statistics.
  CemrlConfig velocity = CemrlConfig::fromText(kTinyConfig);
  CemrlTrainer velocity_trainer(velocity, dir + "_velocity");
  Evaluator velocity_evaluator(velocity, velocity_trainer.model());
  const EvalStats v = velocity_evaluator.run(1, true, 3);
  EXPECT_TRUE(v.directions.empty());
  EXPECT_TRUE(std::isnan(v.class_accuracy));
  EXPECT_FALSE(v.classes_separated);
}

}  // namespace
}  // namespace cemrl
