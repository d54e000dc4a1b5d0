// Environment::jointStates and basePose: what the sim node publishes as joint_states
// and tf, read through the environment instead of MuJoCo's arrays.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "cemrl/env/env_config.h"
#include "cemrl/env/environment.h"
#include "cemrl/io/config_reader.h"

namespace cemrl {
namespace {

EnvConfig shipped(const std::string& name) {
  return EnvConfig::fromYaml(loadYamlFile(packageDir() + "/config/" + name + ".yaml")["env"]);
}

// Steps with actions that differ per actuator, so that a wrong index shows; the last
// step's state stays (a hopper or walker may fall, which ends its episode early).
void walk(Environment& env, int steps) {
  env.reset(3);
  Eigen::VectorXd action(env.actionDim());
  for (int t = 0; t < steps && !env.episodeOver(); ++t) {
    for (int i = 0; i < action.size(); ++i) action[i] = 0.5 * std::sin(0.3 * t + i + 1);
    env.step(action);
  }
}

class JointStates : public ::testing::TestWithParam<std::string> {};

TEST_P(JointStates, AreTheActuatedJointsOfTheSimulationInActuatorOrder) {
  Environment env(shipped(GetParam()));
  walk(env, 25);
  const mjModel* m = env.sim().model();
  const mjData* d = env.sim().data();
  const auto states = env.jointStates();
  ASSERT_EQ(static_cast<int>(states.size()), env.actionDim());
  for (int i = 0; i < m->nu; ++i) {
    const int joint = m->actuator_trnid[2 * i];
    EXPECT_EQ(states[i].name, mj_id2name(m, mjOBJ_JOINT, joint));
    EXPECT_EQ(states[i].name, env.robot().actuatedJoints()[i]);
    EXPECT_EQ(states[i].position, d->qpos[m->jnt_qposadr[joint]]);
    EXPECT_EQ(states[i].velocity, d->qvel[m->jnt_dofadr[joint]]);
    EXPECT_EQ(states[i].effort, d->ctrl[i] * m->actuator_gear[6 * i]);
    EXPECT_NE(states[i].effort, 0.0) << "the walk drives every actuator";
  }
}

TEST_P(JointStates, BasePoseIsTheBaseBodysWorldPose) {
  Environment env(shipped(GetParam()));
  walk(env, 25);
  const mjData* d = env.sim().data();
  const int body = env.sim().bodyId(env.robot().baseBody());
  const BodyPose pose = env.basePose();
  for (int k = 0; k < 3; ++k) EXPECT_EQ(pose.position[k], d->xpos[3 * body + k]);
  double norm = 0.0;
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(pose.orientation[k], d->xquat[4 * body + k]);
    norm += pose.orientation[k] * pose.orientation[k];
  }
  EXPECT_NEAR(norm, 1.0, 1e-9);
  // The robot has moved: the pose is the current one, not the model's reference.
  EXPECT_NE(pose.position[0], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Robots, JointStates,
                         ::testing::Values("cheetah_stationary_vel", "ant_stationary_vel",
                                           "hopper_stationary_vel", "walker2d_stationary_vel"));

}  // namespace
}  // namespace cemrl
