#include "cemrl/env/planar_robot.h"

namespace cemrl {

PlanarRobot::PlanarRobot(const MujocoSim& sim, const std::string& robot,
                         const std::vector<std::string>& joints)
    : actuated_(joints.begin() + 3, joints.end()) {
  for (const auto& joint : joints) {
    if (joint != "rootx") observed_qpos_.push_back(sim.qposAddress(joint));
    observed_qvel_.push_back(sim.dofAddress(joint));
  }
  rootx_qpos_ = sim.qposAddress("rootx");
  rootz_qpos_ = sim.qposAddress("rootz");
  rooty_qpos_ = sim.qposAddress("rooty");
  torso_body_ = sim.bodyId("torso");
  checkActuators(sim, robot, actuated_);
}

int PlanarRobot::observationDim() const {
  return static_cast<int>(observed_qpos_.size() + 3 + observed_qvel_.size());
}

void PlanarRobot::observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const {
  const mjData* d = sim.data();
  int k = 0;
  for (int adr : observed_qpos_) out[k++] = d->qpos[adr];
  for (int i = 0; i < 3; ++i) out[k++] = d->xpos[3 * torso_body_ + i];
  for (int adr : observed_qvel_) out[k++] = d->qvel[adr];
}

double PlanarRobot::forwardPosition(const MujocoSim& sim) const {
  return sim.data()->qpos[rootx_qpos_];
}

}  // namespace cemrl
