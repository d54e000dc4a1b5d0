// Evaluator's acting: the deterministic policy by default, samples of the policy with
// setStochastic (cemrl_eval --stochastic), seeded by run()'s seed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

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

}  // namespace
}  // namespace cemrl
