#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cemrl/eigen_core.h"

#include "cemrl/env/mujoco_sim.h"

namespace cemrl {

// What the environment needs to know about one robot: how to observe it, where it is
// going, which joints it drives and when its state stops being healthy. One subclass
// per robot model. The reward weights (control cost, alive bonus, contact cost) are
// settings of the environment (EnvConfig), not of the robot.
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
  // Where observe() puts the torso's forward (x) position; -1 if it does not.
  virtual int forwardPositionIndex() const { return -1; }

  // Healthy-state termination (model_facts.md). False once the state (after a step)
  // is unhealthy: the environment then ends the episode as a real terminal state
  // (Transition::done). Robots without such a check (half_cheetah) are always healthy.
  virtual bool hasHealthCheck() const { return false; }
  virtual bool healthy(const MujocoSim& /*sim*/) const { return true; }
  // Replaces the torso height range of the health check (m; `high` may be +inf).
  // Throws std::invalid_argument for robots without a health check or for
  // low >= high / NaN.
  virtual void setHealthyZRange(double low, double high);
  // The torso height range the health check uses now; (-inf, +inf) without a check.
  virtual double healthyZLow() const;
  virtual double healthyZHigh() const;

 protected:
  // For setHealthyZRange overrides: throws std::invalid_argument unless low < high
  // (neither NaN; high may be +inf).
  static void checkZRange(const std::string& robot, double low, double high);
};

// Throws std::invalid_argument for unknown names (known: half_cheetah, walker2d,
// hopper, ant).
std::unique_ptr<Robot> makeRobot(const std::string& name, const MujocoModel& model);

// The contact cost's sum (docs/training.md, Environments: the ant): over all bodies and the six
// components of MuJoCo's cfrc_ext (external force on the body, com-based), each
// clipped to [-1, 1], the sum of squares. MuJoCo 2.2's mj_step does not compute
// cfrc_ext (only sensors that need it do), so this runs mj_rnePostConstraint on the
// current data first; that only writes the derived cacc / cfrc_int / cfrc_ext, never
// the state, so the trajectory is the same with or without a contact cost.
double clippedContactForceSquares(MujocoSim& sim);

// Checks, for a robot's constructor, that the model's actuators drive `joints` in
// that order; throws std::invalid_argument naming the robot otherwise.
void checkActuators(const MujocoModel& model, const std::string& robot,
                    const std::vector<std::string>& joints);

}  // namespace cemrl
