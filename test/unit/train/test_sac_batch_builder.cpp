// SAC's minibatch from replay slots: the one-step target of the released code and the
// two choices of the next state's z.
#include <vector>

#include <gtest/gtest.h>

#include "cemrl/train/sac_batch_builder.h"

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
  SacBatchBuilder builder({true});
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

TEST(SacBatchBuilder, NextZNextIsTheFollowingTransitionsOwn) {
  const ReplayBuffer b = buffer();
  SacBatchBuilder builder({false});
  SacBatch<float> batch = sized(3);
  builder.fill(b, {slotOf(1, 1), slotOf(1, 5), slotOf(2, 2)}, batch);
  EXPECT_FLOAT_EQ(batch.z(0, 0), 0.1f);
  EXPECT_FLOAT_EQ(batch.next_z(0, 0), 0.2f) << "step 2's z";
  EXPECT_FLOAT_EQ(batch.next_obs(0, 0), 101.5f) << "still the one-step target";
  EXPECT_FLOAT_EQ(batch.next_z(0, 1), 0.5f) << "the episode's last stored z: its own";
  EXPECT_FLOAT_EQ(batch.next_z(0, 2), 0.3f);
  // Never past an episode: the other episode's task never appears.
  EXPECT_FLOAT_EQ(builder.nextTask()[1], 0.5f);
  EXPECT_FLOAT_EQ(builder.nextTask()[2], 1.0f);
}

TEST(SacBatchBuilder, NextZNextFollowsInterleavedEpisodes) {
  // Two robots feeding one buffer: their transitions alternate.
  ReplayBuffer b(16, kObs, kAct, kLatent);
  for (int s = 1; s <= 4; ++s) {
    for (uint64_t e : {7u, 8u}) {
      const float id = s + 100.0f * e;
      b.add(e, s, Eigen::Vector2f(id, 0), Eigen::VectorXf::Zero(1), s * (e == 7 ? 1.0f : -1.0f),
            Eigen::Vector2f(id + 0.5f, 0), false, static_cast<float>(e));
      b.latents()(0, b.slot(b.size() - 1)) = id;
    }
  }
  SacBatchBuilder builder({false});
  SacBatch<float> batch = sized(2);
  builder.fill(b, {0, 1}, batch);  // step 1 of episodes 7 and 8
  EXPECT_FLOAT_EQ(batch.reward(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(batch.next_z(0, 0), 702.0f);
  EXPECT_FLOAT_EQ(batch.reward(0, 1), -1.0f);
  EXPECT_FLOAT_EQ(batch.next_z(0, 1), 802.0f);
  EXPECT_FLOAT_EQ(builder.nextTask()[1], 8.0f);
}

TEST(SacBatchBuilder, ABatchOfAnotherSizeIsAnError) {
  SacBatchBuilder builder({true});
  SacBatch<float> batch = sized(2);
  EXPECT_THROW(builder.fill(buffer(), {0, 1, 2}, batch), std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
