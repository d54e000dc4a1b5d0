// sac.critic_layer_norm: the config key, that a model built from it and one read back
// from its checkpoint have layer-normalised critics computing the same Q, and that the
// epoch loop trains with it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "cemrl/model/cemrl_model.h"
#include "cemrl/nn/random.h"
#include "cemrl/train/cemrl_config.h"
#include "cemrl/train/cemrl_trainer.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

std::string withCriticLayerNorm(const std::string& value) {
  return tinyConfigWith("sac", "critic_layer_norm: " + value);
}

TEST(CriticLayerNorm, ConfigKeyDefaultsToOffAndRejectsNonBooleans) {
  EXPECT_FALSE(CemrlConfig::fromText(kTinyConfig).sac.critic_layer_norm);
  EXPECT_TRUE(CemrlConfig::fromText(withCriticLayerNorm("true")).sac.critic_layer_norm);
  EXPECT_THROW(CemrlConfig::fromText(withCriticLayerNorm("maybe")), std::invalid_argument);
}

TEST(CriticLayerNorm, ACheckpointBringsItBackWithTheSameQ) {
  const CemrlConfig config = CemrlConfig::fromText(withCriticLayerNorm("true"));
  CemrlModel model(config);
  ASSERT_TRUE(model.sac().q1().hasLayerNorm());
  ASSERT_TRUE(model.sac().targetQ2().hasLayerNorm());
  EXPECT_FALSE(model.sac().policy().hasLayerNorm());
  EXPECT_FALSE(CemrlModel(CemrlConfig::fromText(kTinyConfig)).sac().q1().hasLayerNorm());

  Checkpoint ckpt;
  model.write(ckpt, false);
  const auto back = CemrlModel::read(ckpt, false);
  ASSERT_TRUE(back->sac().q1().hasLayerNorm());
  ASSERT_TRUE(back->sac().q2().hasLayerNorm());
  std::mt19937_64 rng(3);
  nn::Matrix<float> sza(model.sac().q1().inFeatures(), 8);
  nn::fillNormal(sza, rng);
  EXPECT_EQ(nn::Matrix<float>(back->sac().q1().forward(sza)),
            nn::Matrix<float>(model.sac().q1().forward(sza)));
  EXPECT_EQ(nn::Matrix<float>(back->sac().q2().forward(sza)),
            nn::Matrix<float>(model.sac().q2().forward(sza)));
}

TEST(CriticLayerNorm, TheEpochLoopTrainsWithIt) {
  const std::string dir = testing::TempDir() + "cemrl_critic_layer_norm";
  std::filesystem::remove_all(dir);
  CemrlTrainer trainer(CemrlConfig::fromText(withCriticLayerNorm("true")), dir);
  const nn::Matrix<float> before = trainer.model().sac().q1().layers()[0].weight();
  trainer.run();
  const auto& q1 = trainer.model().sac().q1();
  EXPECT_TRUE(q1.hasLayerNorm());
  EXPECT_GT((q1.layers()[0].weight() - before).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_TRUE(q1.layers()[0].weight().allFinite());
  EXPECT_TRUE(CemrlModel::load(dir + "/model.ckpt")->sac().q1().hasLayerNorm());
}

}  // namespace
}  // namespace cemrl
