// train.collect_beside_updates: the next epoch's episodes collected on their own thread
// with a copy of the model taken before the updates (one epoch of policy lag),
// deterministic whatever the thread timing.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cemrl/io/checkpoint.h"
#include "cemrl/train/beside_collection.h"
#include "cemrl/train/cemrl_trainer.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

std::string freshDir(const std::string& name) {
  const std::string dir = testing::TempDir() + "cemrl_beside_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

CemrlConfig besideConfig() {
  return CemrlConfig::fromText(tinyConfigWith("train", "collect_beside_updates: true"));
}

std::vector<float> allWeights(CemrlModel& model) {
  std::vector<float> out;
  auto add = [&](const nn::ParamList<float>& list) {
    for (const auto& p : list) out.insert(out.end(), p.value, p.value + p.size());
  };
  add(model.encoder().params());
  add(model.decoder().params());
  for (const auto& named : model.sac().namedParams()) add(*named.second);
  return out;
}

// The staged batch of `collection` after collecting with `model` beside epoch `epoch`.
std::vector<uint8_t> batchOf(const CemrlConfig& config, const CemrlModel& model, int epoch,
                             uint64_t episodes_before) {
  BesideCollection collection(config);
  collection.setEpisodesCollected(episodes_before);
  collection.start(model, config.train.collect_episodes, config.env.episode_length, epoch);
  collection.finish();
  EXPECT_EQ(collection.episodesCollected(), episodes_before + config.train.collect_episodes);
  return collection.stagedBuffer()->serialize();
}

TEST(CemrlConfig, CollectBesideUpdatesParsesAndRefusesSharedStreams) {
  EXPECT_FALSE(CemrlConfig::fromText("").train.collect_beside_updates);
  EXPECT_TRUE(besideConfig().train.collect_beside_updates);
  EXPECT_THROW(CemrlConfig::fromText("train: {collect_beside_updates: maybe}\n"),
               std::invalid_argument);
  // The ablation's noise stream runs through collection and SAC batches alike.
  try {
    CemrlConfig::fromText(tinyConfigWith("train", "collect_beside_updates: true") +
                          "ablation: {z_noise_std: 5}\n");
    ADD_FAILURE() << "accepted with a z ablation";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collect_beside_updates"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CemrlConfig::fromText("env: {trigger: {mode: none}}\nencoder: {num_classes: 1}\n"
                                     "train: {context_mode: pearl, collect_beside_updates: true}\n"),
               std::invalid_argument);
}

// The copy is taken in start(): whatever the model becomes while the thread runs (the
// updates beside it), the episodes act with the weights it had then.
TEST(BesideCollection, ActsWithTheModelAsItWasAtStart) {
  const CemrlConfig config = besideConfig();
  CemrlModel model(config);
  const std::vector<uint8_t> unchanged = batchOf(config, model, 1, 0);

  BesideCollection collection(config);
  collection.start(model, config.train.collect_episodes, config.env.episode_length, 1);
  // "Updates" beside it: every policy weight moves.
  for (const auto& named : model.sac().namedParams())
    for (const auto& p : *named.second)
      for (long i = 0; i < p.size(); ++i) p.value[i] += 0.25f;
  EXPECT_THROW(collection.start(model, 1, 1, 1), std::logic_error);
  collection.finish();
  ASSERT_NE(collection.stagedBuffer(), nullptr);
  EXPECT_EQ(collection.stagedBuffer()->size(),
            config.train.collect_episodes * config.env.episode_length);
  EXPECT_EQ(collection.stagedBuffer()->serialize(), unchanged);
  // And the moved weights do act otherwise: the comparison above can fail.
  EXPECT_NE(batchOf(config, model, 1, 0), unchanged);
  // The batch's stream is the epoch's: another epoch draws other actions.
  CemrlModel fresh(config);
  EXPECT_EQ(batchOf(config, fresh, 1, 0), unchanged);
  EXPECT_NE(batchOf(config, fresh, 2, 0), unchanged);
}

// Two runs of the same seed give the same bits; the episodes staged beside epoch 2's
// updates are those a collection with epoch 1's model gives, not epoch 2's.
TEST(CemrlTrainer, CollectionBesideUpdatesIsDeterministicAndLagsOneEpoch) {
  const CemrlConfig config = besideConfig();
  const std::string dir = freshDir("a");
  CemrlTrainer a(config, dir);
  a.keepModelsFrom(1);
  CemrlTrainer b(config, freshDir("b"));
  a.run();
  b.run();
  // 2 epochs x 2 episodes x 40 steps trained on; the batch staged for epoch 3 not counted.
  EXPECT_EQ(a.model().env_steps, 160u);
  EXPECT_EQ(a.buffer().size(), 160);
  EXPECT_EQ(allWeights(a.model()), allWeights(b.model()));
  CemrlConfig plain = config;
  plain.train.collect_beside_updates = false;
  CemrlTrainer c(plain, freshDir("plain"));
  c.run();
  EXPECT_EQ(c.model().env_steps, 160u);
  EXPECT_NE(allWeights(a.model()), allWeights(c.model()));

  // Episodes 1-2 (epoch 1, before any update), 3-4 (beside epoch 1's updates, with the
  // initial weights), 5-6 (beside epoch 2's, with epoch 1's weights): staged in the
  // final checkpoint.
  const Checkpoint full = Checkpoint::load(dir + "/checkpoint.ckpt");
  const std::vector<uint8_t>& staged = full.bytes("trainer.staged");
  const auto epoch1 = CemrlModel::load(dir + "/models/model_1.ckpt");
  const auto epoch2 = CemrlModel::load(dir + "/models/model_2.ckpt");
  EXPECT_EQ(batchOf(config, *epoch1, 2, 4), staged);
  EXPECT_NE(batchOf(config, *epoch2, 2, 4), staged);
  // The first batch beside the updates acted with the initial weights.
  CemrlModel initial(config);
  ReplayBuffer trained(config.train.buffer_capacity, 20, 6, config.encoder.latent_dim);
  ReplayBuffer expected(config.train.buffer_capacity, 20, 6, config.encoder.latent_dim);
  BesideCollection replay(config);
  replay.setEpisodesCollected(2);
  replay.start(initial, config.train.collect_episodes, config.env.episode_length, 1);
  replay.finish();
  replay.moveInto(expected);
  for (int i = 0; i < a.buffer().size(); ++i) {
    const int slot = a.buffer().slot(i);
    if (a.buffer().episode(slot) < 3) continue;
    trained.add(a.buffer().episode(slot), a.buffer().step(slot), a.buffer().states().col(slot),
                a.buffer().actions().col(slot), a.buffer().rewards()[slot],
                a.buffer().nextStates().col(slot), a.buffer().done(slot),
                a.buffer().taskParam(slot), a.buffer().baseTask(slot));
  }
  EXPECT_EQ(trained.size(), 80);
  EXPECT_EQ(trained.serialize(), expected.serialize());
}

TEST(CemrlTrainer, CollectionBesideUpdatesResumesExactly) {
  const CemrlConfig config = besideConfig();
  CemrlTrainer straight(config, freshDir("straight"));
  straight.run();
  const std::string dir = freshDir("resumed");
  {
    CemrlTrainer part(config, dir);
    part.runEpoch();
    part.saveCheckpoint();
  }
  CemrlTrainer resumed(config, dir);
  resumed.resume();
  EXPECT_EQ(resumed.epoch(), 1);
  resumed.run();
  EXPECT_EQ(resumed.model().env_steps, straight.model().env_steps);
  EXPECT_EQ(allWeights(resumed.model()), allWeights(straight.model()));
}

}  // namespace
}  // namespace cemrl
