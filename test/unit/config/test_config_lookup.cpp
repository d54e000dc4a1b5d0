// `cemrl_train --config hopper_stationary_vel` finds the shipped config by name, a path
// is taken as given, and a typo says what exists instead of "file not found".
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "cemrl/env/env_config.h"
#include "cemrl/config/cemrl_config.h"
#include "cemrl/config/config_lookup.h"

namespace {

std::string errorOf(const std::string& name_or_path) {
  try {
    cemrl::configPath(name_or_path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigLookup, EveryShippedNameGivesItsFileAndItLoads) {
  const auto names = cemrl::shippedConfigNames();
  ASSERT_GE(names.size(), 15u);  // README's Environments table
  for (const std::string& name : names) {
    const std::string path = cemrl::configPath(name);
    EXPECT_EQ(path, cemrl::packageDir() + "/config/" + name + ".yaml");
    EXPECT_NO_THROW(cemrl::CemrlConfig::fromFile(path)) << name;
  }
  EXPECT_EQ(cemrl::CemrlConfig::fromFile(cemrl::configPath("hopper_stationary_vel")).env.robot,
            "hopper");
}

TEST(ConfigLookup, AnExistingPathIsTakenAsGiven) {
  const std::string path = cemrl::packageDir() + "/config/walker2d_stationary_vel.yaml";
  EXPECT_EQ(cemrl::configPath(path), path);
}

TEST(ConfigLookup, UnknownNamesAndMissingFilesFailListingTheShippedNames) {
  const std::string typo = errorOf("hoper_stationary_vel");
  EXPECT_NE(typo.find("no shipped config of that name"), std::string::npos) << typo;
  EXPECT_NE(typo.find("hopper_stationary_vel"), std::string::npos) << typo;
  const std::string missing = errorOf("/no/such/dir/run.yaml");
  EXPECT_NE(missing.find("'/no/such/dir/run.yaml'"), std::string::npos) << missing;
  EXPECT_EQ(missing.find("no shipped config of that name"), std::string::npos) << missing;
  EXPECT_NE(errorOf(""), "");
  // A name with an extension is a file name, not a shipped config's name.
  EXPECT_NE(errorOf("hopper_stationary_vel.yaml"), "");
}
