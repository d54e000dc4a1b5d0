#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cemrl/env/mujoco_sim.h"

namespace cemrl {

// What the environment needs to know about one robot: how to observe it, where it is
// going and which joints it drives. One subclass per robot model.
class Robot {
 public:
  virtual ~Robot() = default;
  virtual std::string name() const = 0;
  virtual int observationDim() const = 0;
  virtual void observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const = 0;
  // Torso position along the task's forward axis (m).
  virtual double forwardPosition(const MujocoSim& sim) const = 0;
  // Actuated joint names in actuator order (also the URDF's movable joints).
  virtual const std::vector<std::string>& actuatedJoints() const = 0;
  // The body the world -> base_link transform follows.
  virtual std::string baseBody() const = 0;
};

// Throws std::invalid_argument for unknown names (known: half_cheetah).
std::unique_ptr<Robot> makeRobot(const std::string& name, const MujocoSim& sim);

}  // namespace cemrl
