#include "cemrl/env/half_cheetah.h"

#include <stdexcept>

namespace cemrl {

namespace {
const std::vector<std::string> kJoints = {"rootx", "rootz", "rooty", "bthigh", "bshin",
                                          "bfoot", "fthigh", "fshin", "ffoot"};
}

HalfCheetah::HalfCheetah(const MujocoSim& sim)
    : actuated_(kJoints.begin() + 3, kJoints.end()) {
  for (const auto& joint : kJoints) {
    if (joint != "rootx") observed_qpos_.push_back(sim.qposAddress(joint));
    observed_qvel_.push_back(sim.dofAddress(joint));
  }
  rootx_qpos_ = sim.qposAddress("rootx");
  torso_body_ = sim.bodyId("torso");
  const mjModel* m = sim.model();
  if (m->nu != static_cast<int>(actuated_.size())) {
    throw std::invalid_argument("half_cheetah model must have 6 actuators, has " +
                                std::to_string(m->nu));
  }
  for (int i = 0; i < m->nu; ++i) {
    if (m->actuator_trnid[2 * i] != sim.jointId(actuated_[i])) {
      throw std::invalid_argument("half_cheetah actuator " + std::to_string(i) +
                                  " does not drive joint " + actuated_[i]);
    }
  }
}

int HalfCheetah::observationDim() const {
  return static_cast<int>(observed_qpos_.size() + 3 + observed_qvel_.size());
}

void HalfCheetah::observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const {
  const mjData* d = sim.data();
  int k = 0;
  for (int adr : observed_qpos_) out[k++] = d->qpos[adr];
  for (int i = 0; i < 3; ++i) out[k++] = d->xpos[3 * torso_body_ + i];
  for (int adr : observed_qvel_) out[k++] = d->qvel[adr];
}

double HalfCheetah::forwardPosition(const MujocoSim& sim) const {
  return sim.data()->qpos[rootx_qpos_];
}

}  // namespace cemrl
