#include "cemrl/env/walker2d.h"

#include <cmath>

namespace cemrl {

namespace {
const std::vector<std::string> kJoints = {"rootx",           "rootz",           "rooty",
                                          "thigh_joint",     "leg_joint",       "foot_joint",
                                          "thigh_left_joint", "leg_left_joint", "foot_left_joint"};
}

Walker2d::Walker2d(const MujocoSim& sim) : actuated_(kJoints.begin() + 3, kJoints.end()) {
  for (const auto& joint : kJoints) {
    if (joint != "rootx") observed_qpos_.push_back(sim.qposAddress(joint));
    observed_qvel_.push_back(sim.dofAddress(joint));
  }
  rootx_qpos_ = sim.qposAddress("rootx");
  rootz_qpos_ = sim.qposAddress("rootz");
  rooty_qpos_ = sim.qposAddress("rooty");
  torso_body_ = sim.bodyId("torso");
  checkActuators(sim, name(), actuated_);
}

int Walker2d::observationDim() const {
  return static_cast<int>(observed_qpos_.size() + 3 + observed_qvel_.size());
}

void Walker2d::observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const {
  const mjData* d = sim.data();
  int k = 0;
  for (int adr : observed_qpos_) out[k++] = d->qpos[adr];
  for (int i = 0; i < 3; ++i) out[k++] = d->xpos[3 * torso_body_ + i];
  for (int adr : observed_qvel_) out[k++] = d->qvel[adr];
}

double Walker2d::forwardPosition(const MujocoSim& sim) const {
  return sim.data()->qpos[rootx_qpos_];
}

bool Walker2d::healthy(const MujocoSim& sim) const {
  const double z = sim.data()->qpos[rootz_qpos_];
  const double angle = sim.data()->qpos[rooty_qpos_];
  return z > z_low_ && z < z_high_ && angle > -kMaxAngle && angle < kMaxAngle;
}

void Walker2d::setHealthyZRange(double low, double high) {
  checkZRange(name(), low, high);
  z_low_ = low;
  z_high_ = high;
}

}  // namespace cemrl
