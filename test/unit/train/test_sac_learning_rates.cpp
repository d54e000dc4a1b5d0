// sac.lr and its per-network overrides (policy_lr, q_lr, alpha_lr): what the optimisers
// of a built model get, that a checkpoint brings them back, and that bad values are refused.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "cemrl/model/cemrl_model.h"
#include "cemrl/config/cemrl_config.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

struct Rates {
  double policy, q1, q2, alpha;
};

Rates ratesOf(CemrlModel& model) {
  auto& sac = model.sac();
  return {sac.policyOptimizer().learningRate(), sac.q1Optimizer().learningRate(),
          sac.q2Optimizer().learningRate(), sac.alphaOptimizer().learningRate()};
}

Rates ratesFor(const std::string& sac_keys) {
  CemrlModel model(CemrlConfig::fromText(tinyConfigWith("sac", sac_keys)));
  return ratesOf(model);
}

TEST(SacLearningRates, DefaultIsTheReleasedRateForAllFour) {
  CemrlModel model(CemrlConfig::fromText(kTinyConfig));
  const Rates r = ratesOf(model);
  EXPECT_DOUBLE_EQ(r.policy, 3e-4);
  EXPECT_DOUBLE_EQ(r.q1, 3e-4);
  EXPECT_DOUBLE_EQ(r.q2, 3e-4);
  EXPECT_DOUBLE_EQ(r.alpha, 3e-4);
}

TEST(SacLearningRates, LrSetsAllAndEachOverrideOnlyItsOwn) {
  const Rates all = ratesFor("lr: 1e-3");
  EXPECT_DOUBLE_EQ(all.policy, 1e-3);
  EXPECT_DOUBLE_EQ(all.q1, 1e-3);
  EXPECT_DOUBLE_EQ(all.alpha, 1e-3);

  const Rates critics = ratesFor("lr: 2e-4, q_lr: 1e-3");
  EXPECT_DOUBLE_EQ(critics.policy, 2e-4);
  EXPECT_DOUBLE_EQ(critics.q1, 1e-3);
  EXPECT_DOUBLE_EQ(critics.q2, 1e-3);
  EXPECT_DOUBLE_EQ(critics.alpha, 2e-4);

  const Rates actor = ratesFor("policy_lr: 5e-5, alpha_lr: 1e-2");
  EXPECT_DOUBLE_EQ(actor.policy, 5e-5);
  EXPECT_DOUBLE_EQ(actor.q1, 3e-4);
  EXPECT_DOUBLE_EQ(actor.alpha, 1e-2);
}

TEST(SacLearningRates, ACheckpointBringsThemBack) {
  CemrlModel model(CemrlConfig::fromText(tinyConfigWith("sac", "q_lr: 1e-3, policy_lr: 1e-4")));
  Checkpoint ckpt;
  model.write(ckpt, false);
  const Rates back = ratesOf(*CemrlModel::read(ckpt, false));
  EXPECT_DOUBLE_EQ(back.policy, 1e-4);
  EXPECT_DOUBLE_EQ(back.q2, 1e-3);
  EXPECT_DOUBLE_EQ(back.alpha, 3e-4);
}

TEST(SacLearningRates, RefusesRatesThatAreNotPositiveAndFinite) {
  for (const char* bad :
       {"lr: 0", "q_lr: -1e-3", "policy_lr: .nan", "alpha_lr: .inf", "q_lr: fast"}) {
    try {
      CemrlConfig::fromText(tinyConfigWith("sac", bad));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("sac"), std::string::npos) << bad << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace cemrl
