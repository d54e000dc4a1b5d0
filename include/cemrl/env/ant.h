#pragma once

#include "cemrl/env/robot.h"

namespace cemrl {

// Ant quadruped (models/ant.xml), free-floating torso. Observation as in the released
// CEMRL code (model_facts.md): qpos without the torso's x and y (13: z, orientation
// quaternion w x y z, 8 hinges), qvel (14), torso position (3): 30 values. Healthy
// (model_facts.md) while the state is finite and the torso height qpos[2] lies in
// [0.2, 1.0] (inclusive); the released CEMRL direction tasks use [0.3, 10], which a
// config sets with healthy_z_range.
class Ant : public Robot {
 public:
  explicit Ant(const MujocoModel& model);

  std::string name() const override { return "ant"; }
  int observationDim() const override;
  void observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const override;
  // Torso x (m): the goal velocity and direction tasks are along x.
  double forwardPosition(const MujocoSim& sim) const override;
  const std::vector<std::string>& actuatedJoints() const override { return actuated_; }
  std::string baseBody() const override { return "torso"; }
  int forwardPositionIndex() const override { return 13 + 14; }

  bool hasHealthCheck() const override { return true; }
  bool healthy(const MujocoSim& sim) const override;
  void setHealthyZRange(double low, double high) override;
  double healthyZLow() const override { return z_low_; }
  double healthyZHigh() const override { return z_high_; }

  static constexpr double kDefaultZLow = 0.2;   // m, inclusive
  static constexpr double kDefaultZHigh = 1.0;  // m, inclusive

 private:
  int root_qpos_ = 0;
  int root_dof_ = 0;
  int torso_body_ = 0;
  double z_low_ = kDefaultZLow;
  double z_high_ = kDefaultZHigh;
  std::vector<std::string> actuated_;
};

}  // namespace cemrl
