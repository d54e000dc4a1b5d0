// The z ablations of the paper (section 7.2): noise N(0, 5^2) on the encoder's z, or a
// constant z = 0, and the true task as z (the oracle bound), as config switches that
// reach the policy in training and evaluation.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "cemrl/train/cemrl_trainer.h"
#include "cemrl/train/evaluator.h"
#include "cemrl/model/latent_ablation.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

CemrlConfig tinyWith(const std::string& ablation) {
  return CemrlConfig::fromText(std::string(kTinyConfig) + ablation);
}

LatentAblationConfig noise(double std, uint64_t seed) {
  LatentAblationConfig c;
  c.z_noise_std = std;
  c.seed = seed;
  return c;
}

LatentAblationConfig constant() {
  LatentAblationConfig c;
  c.constant_z = true;
  return c;
}

Eigen::MatrixXf codes(int d, int b) {
  Eigen::MatrixXf z(d, b);
  for (int j = 0; j < b; ++j) {
    for (int i = 0; i < d; ++i) z(i, j) = 0.25f * i - 0.5f * j + 1.0f;
  }
  return z;
}

TEST(LatentAblation, ConstantReplacesEveryCodeByZeroAndDrawsNothing) {
  LatentAblation ablation(constant());
  const std::string before = ablation.rngState();
  Eigen::MatrixXf z = codes(2, 7);
  ablation.apply(z);
  EXPECT_TRUE(z.isZero(0.0f)) << z;
  EXPECT_EQ(ablation.rngState(), before);
}

LatentAblationConfig oracle() {
  LatentAblationConfig c;
  c.oracle_z = true;
  return c;
}

TEST(LatentAblation, OracleWritesTheTrueTaskIntoTheFirstDimension) {
  LatentAblation ablation(oracle());
  EXPECT_TRUE(ablation.active());
  const std::string before = ablation.rngState();
  Eigen::MatrixXf z = codes(3, 4);
  Eigen::RowVectorXf task(4);
  task << 0.5f, -1.0f, 2.75f, 0.0f;
  ablation.apply(z, task);
  EXPECT_EQ(Eigen::RowVectorXf(z.row(0)), task);
  EXPECT_TRUE(z.bottomRows(2).isZero(0.0f)) << z;
  EXPECT_EQ(ablation.rngState(), before);
  // Without the true task there is nothing to write: an error, not a silent no-op.
  EXPECT_THROW(ablation.apply(z), std::logic_error);
  Eigen::MatrixXf wrong = codes(1, 3);
  EXPECT_THROW(ablation.apply(wrong, task), std::invalid_argument);
  // The other ablations ignore the true task.
  LatentAblation zero(constant());
  Eigen::MatrixXf c = codes(1, 4);
  zero.apply(c, task);
  EXPECT_TRUE(c.isZero(0.0f));
}

TEST(LatentAblation, NoneLeavesCodesAlone) {
  LatentAblation ablation{LatentAblationConfig{}};
  EXPECT_FALSE(ablation.active());
  Eigen::MatrixXf z = codes(1, 5);
  ablation.apply(z);
  EXPECT_EQ(z, codes(1, 5));
}

TEST(LatentAblation, NoiseHasTheConfiguredSpreadAndIsSeeded) {
  const int n = 20000;
  LatentAblation a(noise(5.0, 11)), b(noise(5.0, 11)), c(noise(5.0, 12));
  Eigen::MatrixXf za = codes(1, n), zb = codes(1, n), zc = codes(1, n);
  a.apply(za);
  b.apply(zb);
  c.apply(zc);
  EXPECT_EQ(za, zb) << "same seed, same noise";
  EXPECT_NE(za, zc);
  const Eigen::ArrayXf diff = (za - codes(1, n)).row(0).array();
  const double mean = diff.mean();
  const double std = std::sqrt((diff - mean).square().mean());
  EXPECT_NEAR(mean, 0.0, 0.15);
  EXPECT_NEAR(std, 5.0, 0.1);
  // Reseeding restarts the stream exactly (the normal draws come in pairs).
  Eigen::MatrixXf one = codes(1, 3), again = codes(1, 3);
  a.seed(4);
  a.apply(one);
  Eigen::MatrixXf extra = codes(1, 1);
  a.apply(extra);
  a.seed(4);
  a.apply(again);
  EXPECT_EQ(one, again);
}

TEST(LatentAblation, StreamStateRoundTrips) {
  LatentAblation a(noise(2.0, 3)), b(noise(2.0, 99));
  Eigen::MatrixXf z = codes(1, 3);
  a.apply(z);  // odd count: a normal value is cached
  b.setRngState(a.rngState());
  Eigen::MatrixXf za = codes(1, 4), zb = codes(1, 4);
  a.apply(za);
  b.apply(zb);
  EXPECT_EQ(za, zb);
  EXPECT_THROW(b.setRngState("not a state"), std::runtime_error);
}

TEST(LatentAblation, ConfigSwitches) {
  const CemrlConfig plain = CemrlConfig::fromText(kTinyConfig);
  EXPECT_FALSE(plain.ablation.active());
  const CemrlConfig noisy = tinyWith("ablation: {z_noise_std: 5.0, seed: 3}\n");
  EXPECT_EQ(noisy.ablation.z_noise_std, 5.0);
  EXPECT_EQ(noisy.ablation.seed, 3u);
  EXPECT_EQ(noisy.ablation.describe(), "z noise N(0, 5^2)");
  EXPECT_TRUE(tinyWith("ablation: {constant_z: true}\n").ablation.constant_z);
  EXPECT_THROW(tinyWith("ablation: {constant_z: true, z_noise_std: 5}\n"), std::invalid_argument);
  EXPECT_THROW(tinyWith("ablation: {z_noise_std: -1}\n"), std::invalid_argument);
  EXPECT_THROW(tinyWith("ablation: {z_noise_st: 5}\n"), std::invalid_argument);
  EXPECT_THROW(tinyWith("ablation: {constant_z: maybe}\n"), std::invalid_argument);
  const CemrlConfig truth = tinyWith("ablation: {oracle_z: true}\n");
  EXPECT_TRUE(truth.ablation.oracle_z);
  EXPECT_EQ(truth.ablation.describe(), "oracle z = true task");
  EXPECT_THROW(tinyWith("ablation: {oracle_z: true, constant_z: true}\n"), std::invalid_argument);
  EXPECT_THROW(tinyWith("ablation: {oracle_z: true, z_noise_std: 5}\n"), std::invalid_argument);
  // One number cannot name tasks across base tasks.
  std::string mixed = kTinyConfig;
  mixed.replace(mixed.find("env:\n"), 5, "env:\n  tasks: {base_tasks: [goal_velocity, rollover]}\n");
  EXPECT_EQ(CemrlConfig::fromText(mixed).env.tasks.baseTasks().size(), 2u);
  try {
    CemrlConfig::fromText(mixed + "ablation: {oracle_z: true}\n");
    ADD_FAILURE() << "oracle z over two base tasks was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("oracle_z"), std::string::npos) << e.what();
  }
}

std::string freshDir(const std::string& name) {
  const std::string dir = testing::TempDir() + "cemrl_ablation_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

struct Seen {
  std::vector<float> belief_z, policy_z, goal;
  int changes = 0;
  double mean_return = 0;
};

Seen evaluate(const CemrlConfig& config, CemrlModel& model,
              const std::optional<LatentAblationConfig>& ablation, bool switching = true) {
  Evaluator evaluator(config, model);
  if (ablation) evaluator.setAblation(*ablation);
  Seen seen;
  const EvalStats stats = evaluator.run(2, switching, 77, [&](const EvalTick& tick) {
    seen.belief_z.push_back(tick.belief->z[0]);
    seen.policy_z.push_back((*tick.policy_z)[0]);
    seen.goal.push_back(static_cast<float>(tick.transition->task.params[0]));
  });
  seen.mean_return = stats.mean_return;
  seen.changes = stats.changes;
  return seen;
}

TEST(LatentAblation, EvaluationFeedsTheAblatedCodeToThePolicy) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  CemrlTrainer trainer(config, freshDir("eval"));
  trainer.runEpoch();  // a trained encoder: z differs from 0 and varies
  CemrlModel& model = trainer.model();

  const Seen plain = evaluate(config, model, std::nullopt);
  EXPECT_EQ(plain.policy_z, plain.belief_z) << "no ablation: the encoder's z";
  ASSERT_GT(plain.belief_z.size(), 10u);

  const Seen zero = evaluate(config, model, constant());
  for (float z : zero.policy_z) ASSERT_EQ(z, 0.0f);
  EXPECT_NE(zero.mean_return, plain.mean_return) << "the policy really acts on the ablated z";

  const Seen noisy = evaluate(config, model, noise(5.0, 1));
  const Seen noisy_again = evaluate(config, model, noise(5.0, 1));
  const Seen noisy_other = evaluate(config, model, noise(5.0, 2));
  EXPECT_EQ(noisy.policy_z, noisy_again.policy_z) << "deterministic with the seed";
  EXPECT_EQ(noisy.mean_return, noisy_again.mean_return);
  EXPECT_NE(noisy.policy_z, noisy_other.policy_z);
  double sq = 0;
  for (size_t i = 0; i < noisy.policy_z.size(); ++i) {
    const double d = noisy.policy_z[i] - noisy.belief_z[i];
    sq += d * d;
  }
  EXPECT_GT(std::sqrt(sq / noisy.policy_z.size()), 2.5) << "noise of std 5 on top of z";

  // The oracle acts on the goal of the step it acts in; with changes inside episodes it
  // learns of one on the step it takes effect, so it lags by at most that tick.
  const Seen fixed = evaluate(config, model, oracle(), false);
  EXPECT_EQ(fixed.policy_z, fixed.goal);
  CemrlConfig often = config;  // changes every 5-8 ticks of the 30-tick episodes
  often.eval.switching = TriggerConfig{TriggerMode::Time, 5, 8, 10.0, 5.0};
  const Seen truth = evaluate(often, model, oracle());
  ASSERT_GT(truth.changes, 2);
  int lagging = 0;
  for (size_t i = 0; i < truth.goal.size(); ++i) lagging += truth.policy_z[i] != truth.goal[i];
  EXPECT_LE(lagging, truth.changes);
  EXPECT_LT(lagging, static_cast<int>(truth.goal.size()) / 4);

  // The config's ablation is the evaluator's default.
  CemrlConfig ablated = config;
  ablated.ablation = constant();
  const Seen by_config = evaluate(ablated, model, std::nullopt);
  EXPECT_EQ(by_config.policy_z, zero.policy_z);
  EXPECT_EQ(by_config.mean_return, zero.mean_return);
  // And an override can switch it off again.
  EXPECT_EQ(evaluate(ablated, model, LatentAblationConfig{}).mean_return, plain.mean_return);
}

std::vector<float> weights(CemrlModel& model) {
  std::vector<float> out;
  for (const auto& named : model.sac().namedParams()) {
    for (const auto& p : *named.second) out.insert(out.end(), p.value, p.value + p.size());
  }
  return out;
}

TEST(LatentAblation, TrainingIsDeterministicAndDiffersFromTheEncodersZ) {
  const CemrlConfig plain = CemrlConfig::fromText(kTinyConfig);
  const CemrlConfig noisy = tinyWith("ablation: {z_noise_std: 5.0, seed: 1}\n");
  const CemrlConfig zero = tinyWith("ablation: {constant_z: true}\n");
  const CemrlConfig truth = tinyWith("ablation: {oracle_z: true}\n");
  CemrlTrainer p(plain, freshDir("plain")), n1(noisy, freshDir("n1")), n2(noisy, freshDir("n2")),
      z(zero, freshDir("zero")), o1(truth, freshDir("o1")), o2(truth, freshDir("o2"));
  for (CemrlTrainer* t : {&p, &n1, &n2, &z, &o1, &o2}) t->run();
  EXPECT_EQ(weights(n1.model()), weights(n2.model()));
  EXPECT_EQ(weights(o1.model()), weights(o2.model()));
  EXPECT_NE(weights(n1.model()), weights(p.model()));
  EXPECT_NE(weights(z.model()), weights(p.model()));
  EXPECT_NE(weights(z.model()), weights(n1.model()));
  EXPECT_NE(weights(o1.model()), weights(p.model()));
  EXPECT_NE(weights(o1.model()), weights(z.model()));
  // The encoder's z is still stored: the ablation changes the policy's input only.
  EXPECT_GT(z.model().env_steps, 0u);
}

TEST(LatentAblation, ResumeContinuesTheNoiseStream) {
  const CemrlConfig noisy = tinyWith("ablation: {z_noise_std: 5.0, seed: 1}\n");
  CemrlTrainer straight(noisy, freshDir("straight"));
  straight.run();
  const std::string dir = freshDir("resumed");
  {
    CemrlTrainer part(noisy, dir);
    part.runEpoch();
    part.saveCheckpoint();
  }
  CemrlTrainer resumed(noisy, dir);
  resumed.resume();
  resumed.run();
  EXPECT_EQ(weights(resumed.model()), weights(straight.model()));
}

}  // namespace
}  // namespace cemrl
