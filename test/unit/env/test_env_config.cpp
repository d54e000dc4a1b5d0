// The YAML config files the launch files and the tools share.
#include <fstream>

#include <gtest/gtest.h>

#include "cemrl/env/env_config.h"
#include "cemrl/env/environment.h"
#include "cemrl/io/config_reader.h"

namespace cemrl {
namespace {

EnvConfig fromText(const std::string& text) { return EnvConfig::fromYaml(YAML::Load(text)["env"]); }

TEST(EnvConfig, ShippedConfigsLoadAndBuildAnEnvironment) {
  for (const char* name : {"cheetah_non_stationary_vel", "cheetah_stationary_vel",
                           "cheetah_non_stationary_dir", "cheetah_stationary_dir"}) {
    const std::string path = packageDir() + "/config/" + name + ".yaml";
    const EnvConfig c = EnvConfig::fromYaml(loadYamlFile(path)["env"]);
    Environment env(c);
    // 20 in the released layout; 19 without the torso's x (observe_forward_position).
    EXPECT_EQ(env.observationDim(), c.observe_forward_position ? 20 : 19) << name;
  }
  const EnvConfig ns = EnvConfig::fromYaml(
      loadYamlFile(packageDir() + "/config/cheetah_non_stationary_vel.yaml")["env"]);
  EXPECT_EQ(ns.episode_length, 800);
  EXPECT_FALSE(ns.observe_forward_position) << "the shipped weights were trained without x";
  EXPECT_EQ(ns.trigger.mode, TriggerMode::Location);
  EXPECT_DOUBLE_EQ(ns.tasks.low, 0.5);
  const EnvConfig st = EnvConfig::fromYaml(
      loadYamlFile(packageDir() + "/config/cheetah_stationary_vel.yaml")["env"]);
  EXPECT_EQ(st.episode_length, 200);
  EXPECT_EQ(st.trigger.mode, TriggerMode::None);
  EXPECT_DOUBLE_EQ(st.tasks.low, 0.0);
}

TEST(EnvConfig, ValuesAreRead) {
  const EnvConfig c = fromText(
      "env: {episode_length: 12, tasks: {family: goal_direction}, "
      "trigger: {mode: time, min_interval_steps: 3, max_interval_steps: 4}}");
  EXPECT_EQ(c.episode_length, 12);
  EXPECT_EQ(c.tasks.family, TaskFamily::GoalDirection);
  EXPECT_EQ(c.trigger.mode, TriggerMode::Time);
  EXPECT_EQ(c.trigger.max_interval_steps, 4);
  EXPECT_EQ(c.frame_skip, 5) << "missing keys keep their defaults";
  EXPECT_TRUE(c.terminate_when_unhealthy) << "termination is on unless a config says no";
  EXPECT_FALSE(fromText("env: {terminate_when_unhealthy: false}").terminate_when_unhealthy);
}

void expectError(const std::string& text, const std::string& mentions) {
  try {
    fromText(text);
    FAIL() << "accepted: " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
  }
}

TEST(EnvConfig, BadConfigsFailNamingTheProblem) {
  expectError("env: {episod_length: 5}", "episod_length");
  expectError("env: {trigger: {mode: sometimes}}", "sometimes");
  expectError("env: {tasks: {family: goal_speed}}", "goal_speed");
  expectError("env: {episode_length: many}", "episode_length");
  expectError("env: {episode_length: 0}", "episode_length");
  expectError("env: {tasks: {low: 3, high: 1}}", "low");
  expectError("env: {trigger: {min_interval_steps: 9, max_interval_steps: 3}}", "interval");
  expectError("env: {reset_noise: {qpos: 0.1, qacc: 1}}", "qacc");
  expectError("env: {terminate_when_unhealthy: sometimes}", "terminate_when_unhealthy");
}

TEST(EnvConfig, MissingOrBrokenFilesFailNamingTheFile) {
  try {
    loadYamlFile("/nonexistent/config.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/config.yaml"), std::string::npos);
  }
  const std::string path = testing::TempDir() + "broken.yaml";
  std::ofstream(path) << "env: {episode_length: [1, 2\n";
  EXPECT_THROW(loadYamlFile(path), std::runtime_error);
}

}  // namespace
}  // namespace cemrl
