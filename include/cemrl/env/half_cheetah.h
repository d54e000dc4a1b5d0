#pragma once

#include "cemrl/env/robot.h"

namespace cemrl {

// Planar half-cheetah. Observation as in the released CEMRL code (cemrl.md section 6):
// qpos without rootx (8), torso position (3), qvel (9): 20 values.
class HalfCheetah : public Robot {
 public:
  explicit HalfCheetah(const MujocoSim& sim);

  std::string name() const override { return "half_cheetah"; }
  int observationDim() const override;
  void observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const override;
  double forwardPosition(const MujocoSim& sim) const override;
  const std::vector<std::string>& actuatedJoints() const override { return actuated_; }
  std::string baseBody() const override { return "torso"; }
  int forwardPositionIndex() const override { return static_cast<int>(observed_qpos_.size()); }

 private:
  std::vector<int> observed_qpos_;
  std::vector<int> observed_qvel_;
  int rootx_qpos_ = 0;
  int torso_body_ = 0;
  std::vector<std::string> actuated_;
};

}  // namespace cemrl
