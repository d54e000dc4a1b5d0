// EnvSpec::fromConfig reads dimensions, joint names and limits from the MJCF model
// without a simulation; these tests hold it to what a full Environment reports.
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cemrl/env/env_config.h"
#include "cemrl/env/env_spec.h"
#include "cemrl/env/environment.h"
#include "cemrl/io/config_reader.h"

namespace cemrl {
namespace {

std::vector<std::string> shippedConfigs() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(packageDir() + "/config")) {
    if (entry.path().extension() == ".yaml") paths.push_back(entry.path().string());
  }
  return paths;
}

EnvConfig envOf(const std::string& path) { return EnvConfig::fromYaml(loadYamlFile(path)["env"]); }

TEST(EnvSpec, EqualsWhatTheEnvironmentReportsForEveryShippedConfig) {
  const std::vector<std::string> paths = shippedConfigs();
  ASSERT_GE(paths.size(), 4u) << "no shipped configs under " << packageDir();
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    const EnvConfig config = envOf(path);
    const EnvSpec spec = EnvSpec::fromConfig(config);
    Environment env(config);
    EXPECT_EQ(spec, env.spec());
    EXPECT_EQ(spec.robot, env.robot().name());
    EXPECT_EQ(spec.observation_dim, env.observationDim());
    EXPECT_EQ(spec.action_dim, env.actionDim());
    EXPECT_DOUBLE_EQ(spec.dt, env.dt());
    EXPECT_EQ(spec.actuated_joints, env.robot().actuatedJoints());
    // What the environment actually produces, not only what it says.
    const Transition& start = env.reset(1);
    EXPECT_EQ(start.next_state.size(), spec.observation_dim);
    const Transition& step = env.step(Eigen::VectorXd::Zero(spec.action_dim));
    EXPECT_EQ(step.next_state.size(), spec.observation_dim);
    // Limits as the simulation's model holds them.
    const mjModel* m = env.sim().model();
    ASSERT_EQ(static_cast<int>(spec.ctrl_low.size()), m->nu);
    ASSERT_EQ(spec.joint_low.size(), spec.actuated_joints.size());
    for (int i = 0; i < m->nu; ++i) {
      if (m->actuator_ctrllimited[i]) {
        EXPECT_EQ(spec.ctrl_low[i], m->actuator_ctrlrange[2 * i]);
        EXPECT_EQ(spec.ctrl_high[i], m->actuator_ctrlrange[2 * i + 1]);
      }
      EXPECT_LT(spec.ctrl_low[i], spec.ctrl_high[i]);
      const int joint = m->actuator_trnid[2 * i];
      EXPECT_EQ(spec.actuated_joints[i], mj_id2name(m, mjOBJ_JOINT, joint));
      if (m->jnt_limited[joint]) {
        EXPECT_EQ(spec.joint_low[i], m->jnt_range[2 * joint]);
        EXPECT_EQ(spec.joint_high[i], m->jnt_range[2 * joint + 1]);
      } else {
        EXPECT_TRUE(std::isinf(spec.joint_low[i]) && std::isinf(spec.joint_high[i]));
      }
    }
  }
}

TEST(EnvSpec, DroppingTheForwardPositionShrinksTheObservation) {
  EnvConfig config = envOf(packageDir() + "/config/cheetah_stationary_vel.yaml");
  config.observe_forward_position = true;
  const EnvSpec with = EnvSpec::fromConfig(config);
  config.observe_forward_position = false;
  const EnvSpec without = EnvSpec::fromConfig(config);
  EXPECT_EQ(without.observation_dim, with.observation_dim - 1);
  EXPECT_NE(with, without);
  EXPECT_EQ(without.observation_dim, Environment(config).observationDim());
}

TEST(EnvSpec, RejectsWhatAnEnvironmentWouldReject) {
  EnvConfig config = envOf(packageDir() + "/config/cheetah_stationary_vel.yaml");
  EnvConfig unknown = config;
  unknown.robot = "quadcopter";
  unknown.model_file = "models/half_cheetah.xml";  // a model that loads: the name is wrong
  EXPECT_THROW(EnvSpec::fromConfig(unknown), std::invalid_argument);
  EnvConfig missing = config;
  missing.model_file = "/nonexistent/robot.xml";
  EXPECT_THROW(EnvSpec::fromConfig(missing), std::runtime_error);
  // A model of another robot: the half-cheetah code finds no such joints.
  EnvConfig wrong_model = config;
  wrong_model.model_file = "models/ant.xml";
  EXPECT_THROW(EnvSpec::fromConfig(wrong_model), std::invalid_argument);
  // The cheetah has no healthy-state check to take a range.
  EnvConfig health = config;
  health.healthy_z_range = {0.5, 1.0};
  EXPECT_THROW(EnvSpec::fromConfig(health), std::invalid_argument);
  EXPECT_THROW(Environment{health}, std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
