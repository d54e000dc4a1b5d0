// Evaluator's acting: the deterministic policy by default, samples of the policy with
// setStochastic (cemrl_eval --stochastic), seeded by run()'s seed; and the task set its
// episodes draw from (cemrl_eval --tasks).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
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

}  // namespace
}  // namespace cemrl
