#include "cemrl/env/env_spec.h"

#include <limits>
#include <stdexcept>

namespace cemrl {

EnvSpec EnvSpec::fromConfig(const EnvConfig& config) {
  config.validate();
  const MujocoModel model(config.resolvedModelFile());
  // The robot class's constructor checks that the model has its joints and actuators.
  const std::unique_ptr<Robot> robot = makeRobot(config.robot, model);
  if (!config.healthy_z_range.empty()) {
    robot->setHealthyZRange(config.healthy_z_range[0], config.healthy_z_range[1]);
  }
  return of(config, model, *robot);
}

EnvSpec EnvSpec::of(const EnvConfig& config, const MujocoModel& model, const Robot& robot) {
  const mjModel* m = model.get();
  EnvSpec spec;
  spec.robot = config.robot;
  spec.observation_dim = robot.observationDim();
  if (!config.observe_forward_position) {
    if (robot.forwardPositionIndex() < 0) {
      throw std::invalid_argument("env.observe_forward_position: false: robot '" + config.robot +
                                  "' has no forward position in its observation");
    }
    spec.observation_dim -= 1;
  }
  if (config.tasks.includes(TaskFamily::Rollover) || config.tasks.includes(TaskFamily::StandUp)) {
    try {
      model.qposAddress("rooty");
      model.qposAddress("rootz");
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("config env.tasks: rollover and stand_up need a planar "
                                  "robot with root joints rooty and rootz; robot '" +
                                  config.robot + "': " + e.what());
    }
  }
  spec.action_dim = m->nu;
  spec.dt = config.frame_skip * m->opt.timestep;
  spec.actuated_joints = robot.actuatedJoints();
  for (int i = 0; i < m->nu; ++i) {
    const bool limited = m->actuator_ctrllimited[i];
    spec.ctrl_low.push_back(limited ? m->actuator_ctrlrange[2 * i] : -1.0);
    spec.ctrl_high.push_back(limited ? m->actuator_ctrlrange[2 * i + 1] : 1.0);
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const std::string& name : spec.actuated_joints) {
    const int j = model.jointId(name);
    const bool limited = m->jnt_limited[j];
    spec.joint_low.push_back(limited ? m->jnt_range[2 * j] : -kInf);
    spec.joint_high.push_back(limited ? m->jnt_range[2 * j + 1] : kInf);
  }
  return spec;
}

bool EnvSpec::operator==(const EnvSpec& o) const {
  return robot == o.robot && observation_dim == o.observation_dim &&
         action_dim == o.action_dim && dt == o.dt && actuated_joints == o.actuated_joints &&
         ctrl_low == o.ctrl_low && ctrl_high == o.ctrl_high && joint_low == o.joint_low &&
         joint_high == o.joint_high;
}

}  // namespace cemrl
