#pragma once

#include <string>
#include <vector>

#include "cemrl/env/robot.h"

namespace cemrl {

// What half_cheetah, walker2d and hopper share: a torso on the rootx / rootz / rooty
// slide-slide-hinge chain, the other joints actuated in order, and the observation of
// the released half-cheetah code (docs/training.md, Environments): qpos without rootx, the torso's
// position (3), qvel.
class PlanarRobot : public Robot {
 public:
  int observationDim() const override;
  void observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const override;
  double forwardPosition(const MujocoSim& sim) const override;
  const std::vector<std::string>& actuatedJoints() const override { return actuated_; }
  std::string baseBody() const override { return "torso"; }
  int forwardPositionIndex() const override { return static_cast<int>(observed_qpos_.size()); }

 protected:
  // joints: rootx, rootz, rooty, then the actuated joints in actuator order. Throws
  // std::invalid_argument (naming `robot`) when the model's actuators differ.
  PlanarRobot(const MujocoModel& model, const std::string& robot,
              const std::vector<std::string>& joints);

  int rootx_qpos_ = 0;
  int rootz_qpos_ = 0;  // torso height
  int rooty_qpos_ = 0;  // torso angle

 private:
  std::vector<int> observed_qpos_;
  std::vector<int> observed_qvel_;
  int torso_body_ = 0;
  std::vector<std::string> actuated_;
};

}  // namespace cemrl
