#pragma once

#include <string>
#include <vector>

#include "cemrl/env/env_config.h"
#include "cemrl/env/mujoco_model.h"
#include "cemrl/env/robot.h"

namespace cemrl {

// An environment as its users see it from outside: the sizes the networks are built
// for, the joints the ROS side names, and the limits. Read from the robot's MJCF model
// and the robot class's observation layout, without a simulation (no mjData, nothing
// stepped), so that checking a config or installing a policy does not build an
// Environment. Environment::spec() is the same for the environment itself.
struct EnvSpec {
  std::string robot;
  int observation_dim = 0;  // Environment::observationDim(): less a dropped forward position
  int action_dim = 0;       // the model's actuators
  double dt = 0.0;          // s per control step: frame_skip physics steps
  std::vector<std::string> actuated_joints;  // in actuator order
  // Per actuator: the control range actions in [-1, 1] are mapped to; [-1, 1] where the
  // actuator is not ctrllimited.
  std::vector<double> ctrl_low, ctrl_high;
  // Per actuated joint (same order): the joint's range; -inf / +inf where not limited.
  std::vector<double> joint_low, joint_high;

  // Loads config.resolvedModelFile() as a model only and checks that the robot, the
  // model and the config fit together, as building an Environment would: throws
  // std::invalid_argument (a config or model that does not fit, naming it) or
  // std::runtime_error (a model file MuJoCo cannot load).
  static EnvSpec fromConfig(const EnvConfig& config);
  // The same from a loaded model and the robot built on it (its health range already
  // set from the config). Throws std::invalid_argument as fromConfig does.
  static EnvSpec of(const EnvConfig& config, const MujocoModel& model, const Robot& robot);

  bool operator==(const EnvSpec& other) const;
  bool operator!=(const EnvSpec& other) const { return !(*this == other); }
};

}  // namespace cemrl
