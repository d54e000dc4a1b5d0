#include "cemrl/env/hopper.h"

#include <cmath>

namespace cemrl {

namespace {
const std::vector<std::string> kJoints = {"rootx",       "rootz",     "rooty",
                                          "thigh_joint", "leg_joint", "foot_joint"};
}

Hopper::Hopper(const MujocoSim& sim) : actuated_(kJoints.begin() + 3, kJoints.end()) {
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

int Hopper::observationDim() const {
  return static_cast<int>(observed_qpos_.size() + 3 + observed_qvel_.size());
}

void Hopper::observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const {
  const mjData* d = sim.data();
  int k = 0;
  for (int adr : observed_qpos_) out[k++] = d->qpos[adr];
  for (int i = 0; i < 3; ++i) out[k++] = d->xpos[3 * torso_body_ + i];
  for (int adr : observed_qvel_) out[k++] = d->qvel[adr];
}

double Hopper::forwardPosition(const MujocoSim& sim) const {
  return sim.data()->qpos[rootx_qpos_];
}

bool Hopper::healthy(const MujocoSim& sim) const {
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  // s = (qpos, qvel) of the classic model; s[2:] leaves out the rootx and rootz
  // positions, so every other position and every velocity must stay below 100.
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) return false;
    if (i != rootx_qpos_ && i != rootz_qpos_ && !(std::abs(d->qpos[i]) < kMaxState)) return false;
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!(std::abs(d->qvel[i]) < kMaxState)) return false;
  }
  const double z = d->qpos[rootz_qpos_];
  const double angle = d->qpos[rooty_qpos_];
  return z > z_low_ && z < z_high_ && std::abs(angle) < kMaxAngle;
}

void Hopper::setHealthyZRange(double low, double high) {
  checkZRange(name(), low, high);
  z_low_ = low;
  z_high_ = high;
}

}  // namespace cemrl
