#include "cemrl/env/planar_robot.h"

namespace cemrl {

PlanarRobot::PlanarRobot(const MujocoModel& model, const std::string& robot,
                         const std::vector<std::string>& joints)
    : actuated_(joints.begin() + 3, joints.end()) {
  for (const auto& joint : joints) {
    if (joint != "rootx") observed_qpos_.push_back(model.qposAddress(joint));
    observed_qvel_.push_back(model.dofAddress(joint));
  }
  rootx_qpos_ = model.qposAddress("rootx");
  rootz_qpos_ = model.qposAddress("rootz");
  rooty_qpos_ = model.qposAddress("rooty");
  torso_body_ = model.bodyId("torso");
  checkActuators(model, robot, actuated_);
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
