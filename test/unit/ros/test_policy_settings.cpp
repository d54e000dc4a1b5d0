// policy_node's live settings (policy_settings.h): what is refused and with which
// message, and which z ablation each setting acts with.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "cemrl_ros/policy_settings.h"

namespace {

using cemrl_ros::PolicySettings;

std::string refusal(const PolicySettings& s) {
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PolicySettings, TheDefaultsAreValid) { EXPECT_EQ(refusal(PolicySettings()), ""); }

TEST(PolicySettings, RefusesBadValuesNamingTheParameter) {
  PolicySettings s;
  s.ablation = "bogus";
  EXPECT_EQ(refusal(s), "~ablation must be checkpoint, none, noise or constant, got 'bogus'");
  s = PolicySettings();
  s.belief_timeout = 0.0;
  EXPECT_EQ(refusal(s), "~belief_timeout must be > 0 (s), got 0");
  s.belief_timeout = std::nan("");
  EXPECT_NE(refusal(s).find("~belief_timeout"), std::string::npos);
  s = PolicySettings();
  s.ablation = "noise";
  s.z_noise_std = -1.0;
  EXPECT_EQ(refusal(s).rfind("~z_noise_std: ", 0), 0u) << refusal(s);
  s.ablation = "none";
  EXPECT_EQ(refusal(s), "") << "the std only matters to the noise ablation";
}

TEST(PolicySettings, AblationComesFromTheCheckpointOrTheSetting) {
  cemrl::LatentAblationConfig trained;
  trained.z_noise_std = 2.0;
  PolicySettings s;
  cemrl::LatentAblationConfig a = s.ablationFor(trained, 7);
  EXPECT_EQ(a.z_noise_std, 2.0) << "checkpoint: the trained one";
  EXPECT_EQ(a.seed, 7u);
  s.ablation = "none";
  EXPECT_FALSE(s.ablationFor(trained, 7).active());
  s.ablation = "noise";
  s.z_noise_std = 3.0;
  a = s.ablationFor(trained, 8);
  EXPECT_EQ(a.z_noise_std, 3.0);
  EXPECT_FALSE(a.constant_z);
  s.ablation = "constant";
  a = s.ablationFor(trained, 8);
  EXPECT_TRUE(a.constant_z);
  EXPECT_EQ(a.z_noise_std, 0.0);
}

TEST(PolicySettings, ATrainedOracleIsRefusedOnlyWhenActedOn) {
  cemrl::LatentAblationConfig oracle;
  oracle.oracle_z = true;
  PolicySettings s;
  EXPECT_THROW(s.ablationFor(oracle, 0), std::invalid_argument);
  s.ablation = "none";
  EXPECT_FALSE(s.ablationFor(oracle, 0).oracle_z);
}

TEST(PolicySettings, DescribesEverySettingWithItsUnit) {
  PolicySettings s;
  s.deterministic = false;
  const cemrl_ros::Settings d = s.describe();
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].name, "deterministic");
  EXPECT_EQ(d[0].value, "false");
  EXPECT_EQ(d[1].value, "checkpoint");
  EXPECT_EQ(d[2].value, "5");
  EXPECT_EQ(d[3].value, "0.1 s");
}

}  // namespace
