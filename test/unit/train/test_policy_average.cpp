// averagePolicies (cemrl_average): the policy becomes the mean of the models' policies,
// everything else stays the target's, and models of another config are refused.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cemrl/train/policy_average.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

std::vector<float> flat(const nn::ParamList<float>& params) {
  std::vector<float> out;
  for (const auto& p : params) out.insert(out.end(), p.value, p.value + p.size());
  return out;
}

void addToPolicy(CemrlModel& model, float delta) {
  for (const auto& p : model.sac().policyParams()) p.valueMap().array() += delta;
}

TEST(PolicyAverage, PolicyIsTheMeanAndTheRestStaysTheTargets) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  CemrlModel a(config), b(config), c(config);
  addToPolicy(b, 1.0f);
  addToPolicy(c, 2.0f);
  for (const auto& p : c.sac().q1Params()) p.valueMap().array() += 5.0f;
  for (const auto& p : c.encoder().params()) p.valueMap().array() += 5.0f;
  const std::vector<float> a_policy = flat(a.sac().policyParams());
  const std::vector<float> c_q1 = flat(c.sac().q1Params());
  const std::vector<float> c_encoder = flat(c.encoder().params());

  averagePolicies(c, {&a, &b, &c});

  const std::vector<float> averaged = flat(c.sac().policyParams());
  ASSERT_EQ(averaged.size(), a_policy.size());
  for (std::size_t i = 0; i < averaged.size(); ++i) {
    ASSERT_NEAR(averaged[i], a_policy[i] + 1.0f, 1e-5f) << "weight " << i;
  }
  EXPECT_EQ(flat(c.sac().q1Params()), c_q1);
  EXPECT_EQ(flat(c.encoder().params()), c_encoder);
  EXPECT_EQ(flat(a.sac().policyParams()), a_policy) << "the sources are left as they were";
}

TEST(PolicyAverage, OneModelIsItself) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  CemrlModel a(config);
  const std::vector<float> before = flat(a.sac().policyParams());
  averagePolicies(a, {&a});
  EXPECT_EQ(flat(a.sac().policyParams()), before);
}

TEST(PolicyAverage, RefusesNoModelsAndOtherConfigs) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  std::string narrower = kTinyConfig;
  const std::string sac = "sac: {hidden: [16, 16]}";
  ASSERT_NE(narrower.find(sac), std::string::npos);
  narrower.replace(narrower.find(sac), sac.size(), "sac: {hidden: [8, 8]}");
  const CemrlConfig other = CemrlConfig::fromText(narrower);
  CemrlModel a(config), b(other);
  EXPECT_THROW(averagePolicies(a, {}), std::invalid_argument);
  EXPECT_THROW(averagePolicies(a, {&a, &b}), std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
