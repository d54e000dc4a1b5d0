// SAC's minibatch from replay slots: the one-step target of the released code, and
// n-step returns that stop at episode ends and terminals.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cemrl/train/cemrl_config.h"
#include "cemrl/train/cemrl_trainer.h"
#include "cemrl/train/sac_batch_builder.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

constexpr int kObs = 2, kAct = 1, kLatent = 1;

// Episode 1: steps 1-5, rewards 1, 2, 3, 4, 5, truncated (never done). Episode 2: steps
// 1-3, rewards 10, 20, 30, the last one terminal. Every state value is the transition's
// step plus 100 * its episode, so that a next state names where a target bootstraps.
// The true task parameter is 0.5 * episode, the stored z 0.1 * step.
ReplayBuffer buffer() {
  ReplayBuffer b(32, kObs, kAct, kLatent);
  auto add = [&](uint64_t e, int step, float r, bool done) {
    const float id = step + 100.0f * e;
    b.add(e, step, Eigen::Vector2f(id, 0), Eigen::VectorXf::Constant(1, 0.1f * step), r,
          Eigen::Vector2f(id + 0.5f, 1), done, 0.5f * e);
    b.latents()(0, b.slot(b.size() - 1)) = 0.1f * step;
  };
  for (int s = 1; s <= 5; ++s) add(1, s, static_cast<float>(s), false);
  for (int s = 1; s <= 3; ++s) add(2, s, 10.0f * s, s == 3);
  return b;
}

SacBatch<float> sized(int n) {
  SacConfig c;
  c.obs_dim = kObs;
  c.action_dim = kAct;
  c.latent_dim = kLatent;
  SacBatch<float> batch;
  batch.resize(c, n);
  return batch;
}

// Slots of (episode, step) in the buffer above: added in order, none overwritten.
int slotOf(int episode, int step) { return episode == 1 ? step - 1 : 5 + step - 1; }

TEST(SacBatchBuilder, OneStepIsTheTransitionItself) {
  const ReplayBuffer b = buffer();
  SacBatchBuilder builder({1, 0.9, true});
  SacBatch<float> batch = sized(3);
  builder.fill(b, {slotOf(1, 2), slotOf(1, 5), slotOf(2, 3)}, batch);
  EXPECT_FLOAT_EQ(batch.reward(0, 0), 2.0f);
  EXPECT_FLOAT_EQ(batch.next_obs(0, 0), 102.5f);
  EXPECT_FLOAT_EQ(batch.not_done(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(batch.not_done(0, 1), 1.0f) << "a truncation still bootstraps";
  EXPECT_FLOAT_EQ(batch.not_done(0, 2), 0.0f) << "a terminal does not";
  EXPECT_FLOAT_EQ(batch.obs(0, 2), 203.0f);
  EXPECT_FLOAT_EQ(batch.action(0, 1), 0.5f);
  EXPECT_FLOAT_EQ(batch.z(0, 0), 0.2f);
  EXPECT_FLOAT_EQ(batch.next_z(0, 0), 0.2f) << "next_z same: the transition's own";
  EXPECT_FLOAT_EQ(builder.task()[2], 1.0f);
}

TEST(SacBatchBuilder, NStepSumsDiscountedRewardsAndStopsAtEpisodeEnds) {
  const ReplayBuffer b = buffer();
  const double g = 0.9;
  SacBatchBuilder builder({3, g, false});
  SacBatch<float> batch = sized(4);
  builder.fill(b, {slotOf(1, 1), slotOf(1, 4), slotOf(2, 1), slotOf(2, 2)}, batch);
  // Episode 1 step 1: three rewards, bootstraps after step 3 with gamma^3.
  EXPECT_FLOAT_EQ(batch.reward(0, 0), static_cast<float>(1 + g * 2 + g * g * 3));
  EXPECT_FLOAT_EQ(batch.next_obs(0, 0), 103.5f);
  EXPECT_FLOAT_EQ(batch.not_done(0, 0), static_cast<float>(g * g));
  EXPECT_FLOAT_EQ(batch.obs(0, 0), 101.0f) << "the state and action stay the sample's";
  EXPECT_FLOAT_EQ(batch.z(0, 0), 0.1f);
  EXPECT_FLOAT_EQ(batch.next_z(0, 0), 0.4f) << "next_z next: after the last step taken";
  // Step 4 of 5 (truncated after 5): two rewards, bootstraps from step 5's next state.
  EXPECT_FLOAT_EQ(batch.reward(0, 1), static_cast<float>(4 + g * 5));
  EXPECT_FLOAT_EQ(batch.next_obs(0, 1), 105.5f);
  EXPECT_FLOAT_EQ(batch.not_done(0, 1), static_cast<float>(g));
  EXPECT_FLOAT_EQ(batch.next_z(0, 1), 0.5f) << "the episode's last stored z";
  // Episode 2 step 1: three rewards up to the terminal, no bootstrap.
  EXPECT_FLOAT_EQ(batch.reward(0, 2), static_cast<float>(10 + g * 20 + g * g * 30));
  EXPECT_FLOAT_EQ(batch.not_done(0, 2), 0.0f);
  // Step 2: the terminal step 3 ends the sum after two rewards.
  EXPECT_FLOAT_EQ(batch.reward(0, 3), static_cast<float>(20 + g * 30));
  EXPECT_FLOAT_EQ(batch.next_obs(0, 3), 203.5f);
  EXPECT_FLOAT_EQ(batch.not_done(0, 3), 0.0f);
  // Never past an episode: the other episode's task never appears.
  EXPECT_FLOAT_EQ(builder.task()[2], 1.0f);
  EXPECT_FLOAT_EQ(builder.nextTask()[1], 0.5f);
}

TEST(SacBatchBuilder, RewardOffsetShiftsEveryRewardOfTheSum) {
  const ReplayBuffer b = buffer();
  const double g = 0.9;
  SacBatchBuilder builder({3, g, true});
  EXPECT_FLOAT_EQ(builder.rewardOffset(), 0.0f) << "off by default";
  builder.setRewardOffset(2.0f);
  SacBatch<float> batch = sized(2);
  builder.fill(b, {slotOf(1, 1), slotOf(2, 2)}, batch);
  EXPECT_FLOAT_EQ(batch.reward(0, 0), static_cast<float>((1 - 2) + g * (2 - 2) + g * g * (3 - 2)));
  EXPECT_FLOAT_EQ(batch.reward(0, 1), static_cast<float>((20 - 2) + g * (30 - 2)));
  EXPECT_FLOAT_EQ(batch.not_done(0, 0), static_cast<float>(g * g)) << "bootstrap unchanged";
  SacBatchBuilder one({1, g, true});
  one.setRewardOffset(-0.5f);
  one.fill(b, {slotOf(1, 4), slotOf(2, 3)}, batch);
  EXPECT_FLOAT_EQ(batch.reward(0, 0), 4.5f);
  EXPECT_FLOAT_EQ(batch.reward(0, 1), 30.5f);
}

TEST(SacBatchBuilder, NStepFollowsInterleavedEpisodes) {
  // Two robots feeding one buffer: their transitions alternate.
  ReplayBuffer b(16, kObs, kAct, kLatent);
  for (int s = 1; s <= 4; ++s) {
    for (uint64_t e : {7u, 8u}) {
      const float id = s + 100.0f * e;
      b.add(e, s, Eigen::Vector2f(id, 0), Eigen::VectorXf::Zero(1), s * (e == 7 ? 1.0f : -1.0f),
            Eigen::Vector2f(id + 0.5f, 0), false);
    }
  }
  SacBatchBuilder builder({2, 0.5, true});
  SacBatch<float> batch = sized(2);
  builder.fill(b, {0, 1}, batch);  // step 1 of episodes 7 and 8
  EXPECT_FLOAT_EQ(batch.reward(0, 0), 1.0f + 0.5f * 2.0f);
  EXPECT_FLOAT_EQ(batch.next_obs(0, 0), 702.5f);
  EXPECT_FLOAT_EQ(batch.reward(0, 1), -1.0f - 0.5f * 2.0f);
  EXPECT_FLOAT_EQ(batch.next_obs(0, 1), 802.5f);
}

TEST(SacBatchBuilder, BadSettingsAndSizesAreErrors) {
  EXPECT_THROW(SacBatchBuilder({0, 0.99, true}), std::invalid_argument);
  EXPECT_THROW(SacBatchBuilder({3, 1.5, true}), std::invalid_argument);
  SacBatchBuilder builder({1, 0.99, true});
  SacBatch<float> batch = sized(2);
  EXPECT_THROW(builder.fill(buffer(), {0, 1, 2}, batch), std::invalid_argument);
  // The config key, its default and its range.
  EXPECT_EQ(CemrlConfig::fromText(kTinyConfig).train.n_step, 1);
  std::string text = tinyConfigWith("train", "n_step: 3");
  EXPECT_EQ(CemrlConfig::fromText(text).train.n_step, 3);
  text.replace(text.find("n_step: 3"), 9, "n_step: 0");
  EXPECT_THROW(CemrlConfig::fromText(text), std::invalid_argument);
}

std::vector<float> sacWeights(CemrlTrainer& trainer) {
  std::vector<float> out;
  for (const auto& named : trainer.model().sac().namedParams()) {
    for (const auto& p : *named.second) out.insert(out.end(), p.value, p.value + p.size());
  }
  return out;
}

// SAC's weights after the config's whole run, in a fresh directory of that name.
std::vector<float> trainedWeights(const std::string& text, const std::string& name) {
  const std::string dir = testing::TempDir() + "cemrl_batch_" + name;
  std::filesystem::remove_all(dir);
  CemrlTrainer trainer(CemrlConfig::fromText(text), dir);
  trainer.run();
  return sacWeights(trainer);
}

// Training with the train keys repeats to the bit with the seed and ends with other
// weights than the tiny config's own: the setting reaches SAC's updates.
void expectSeededAndEffective(const std::string& keys, const std::string& name) {
  const std::string changed = tinyConfigWith("train", keys);
  const std::vector<float> plain = trainedWeights(kTinyConfig, "plain"),
                           a = trainedWeights(changed, name + "_a"),
                           b = trainedWeights(changed, name + "_b");
  EXPECT_EQ(a, b) << keys << ": same seed, same weights";
  EXPECT_NE(a, plain) << keys << ": no effect on SAC";
}

TEST(SacBatchBuilder, TheTrainerLearnsOnNStepTargets) {
  expectSeededAndEffective("n_step: 3", "nstep");
}

TEST(SacBatchBuilder, TheTrainerCentresRewardsOnTheBuffersMean) {
  EXPECT_FALSE(CemrlConfig::fromText(kTinyConfig).train.reward_centering);
  expectSeededAndEffective("reward_centering: true", "centred");
}

TEST(SacBatchBuilder, RewardCentringIsRefusedWhereEpisodesEndInTerminals) {
  std::string hopper = tinyConfigWith("train", "reward_centering: true");
  hopper.replace(hopper.find("env:\n"), 5, "env:\n  robot: hopper\n");
  const std::string dir = testing::TempDir() + "cemrl_centring_hopper";
  try {
    CemrlTrainer trainer(CemrlConfig::fromText(hopper), dir);
    ADD_FAILURE() << "a hopper that can fall was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("terminate_when_unhealthy"), std::string::npos)
        << e.what();
  }
  // Without terminal states the shift is harmless again.
  std::string no_falls = hopper;
  no_falls.replace(no_falls.find("robot: hopper\n"), 14,
                   "robot: hopper\n  terminate_when_unhealthy: false\n");
  EXPECT_NO_THROW(CemrlTrainer(CemrlConfig::fromText(no_falls), dir + "_no_falls"));
}

}  // namespace
}  // namespace cemrl
