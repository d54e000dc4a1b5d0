// Environment::jointStates, basePose and baseVelocity: what the sim node publishes as
// joint_states, tf and odom, read through the environment instead of MuJoCo's arrays.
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

// The twist in the base's own frame, rotated into the world, is the root joints'
// velocity: for the planar robots rootx, rootz slide and rooty hinges at the torso's
// origin; the ant's free joint has the world linear velocity and the local angular one.
// After forward(), so that MuJoCo's kinematics are those of the current qvel.
TEST_P(JointStates, BaseVelocityIsTheRootJointsVelocityInTheBaseFrame) {
  Environment env(shipped(GetParam()));
  walk(env, 25);
  env.sim().forward();
  const mjModel* m = env.sim().model();
  const mjData* d = env.sim().data();
  const BodyPose pose = env.basePose();
  const BodyVelocity v = env.baseVelocity();
  mjtNum rotation[9], world_linear[3];
  mju_quat2Mat(rotation, pose.orientation);
  mju_mulMatVec(world_linear, rotation, v.linear, 3, 3);
  const bool free = m->jnt_type[0] == mjJNT_FREE;
  if (free) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(world_linear[k], d->qvel[k], 1e-9) << "world linear " << k;
      EXPECT_NEAR(v.angular[k], d->qvel[3 + k], 1e-9) << "local angular " << k;
    }
  } else {
    const int x = m->jnt_dofadr[env.sim().jointId("rootx")];
    const int z = m->jnt_dofadr[env.sim().jointId("rootz")];
    const int pitch = m->jnt_dofadr[env.sim().jointId("rooty")];
    EXPECT_NEAR(world_linear[0], d->qvel[x], 1e-9);
    EXPECT_NEAR(world_linear[1], 0.0, 1e-9);
    EXPECT_NEAR(world_linear[2], d->qvel[z], 1e-9);
    // A hinge about the world y axis: the same axis in the torso's frame.
    EXPECT_NEAR(v.angular[1], d->qvel[pitch], 1e-9);
  }
  EXPECT_GT(std::abs(world_linear[0]) + std::abs(world_linear[2]), 0.01) << "it moves";
}

// Without forward(), pose and twist come from the same (previous substep's) kinematics:
// the twist is MuJoCo's world-frame velocity of the body turned by basePose()'s
// orientation into the base frame (the ant turns, so a wrong frame shows).
TEST_P(JointStates, BaseVelocityIsInTheFrameOfBasePose) {
  Environment env(shipped(GetParam()));
  walk(env, 25);
  const int body = env.sim().bodyId(env.robot().baseBody());
  mjtNum world[6];
  mj_objectVelocity(env.sim().model(), env.sim().data(), mjOBJ_XBODY, body, world, 0);
  const BodyPose pose = env.basePose();
  mjtNum rotation[9], angular[3], linear[3];
  mju_quat2Mat(rotation, pose.orientation);
  mju_mulMatTVec(angular, rotation, world, 3, 3);
  mju_mulMatTVec(linear, rotation, world + 3, 3, 3);
  const BodyVelocity v = env.baseVelocity();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(v.angular[k], angular[k], 1e-9) << k;
    EXPECT_NEAR(v.linear[k], linear[k], 1e-9) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, JointStates,
                         ::testing::Values("cheetah_stationary_vel", "ant_stationary_vel",
                                           "hopper_stationary_vel", "walker2d_stationary_vel"));

}  // namespace
}  // namespace cemrl
