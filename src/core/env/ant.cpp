#include "cemrl/env/ant.h"

#include <cmath>
#include <stdexcept>

namespace cemrl {

namespace {
const std::vector<std::string> kActuated = {"hip_1", "ankle_1", "hip_2", "ankle_2",
                                            "hip_3", "ankle_3", "hip_4", "ankle_4"};
}

Ant::Ant(const MujocoModel& model) : actuated_(kActuated) {
  const mjModel* m = model.get();
  const int root = model.jointId("root");
  if (m->jnt_type[root] != mjJNT_FREE) {
    throw std::invalid_argument("ant model: joint 'root' must be a free joint");
  }
  // The layout below reads qpos / qvel as a whole: free joint first, then the hinges.
  if (m->jnt_qposadr[root] != 0 || m->jnt_dofadr[root] != 0 || m->nq != 15 || m->nv != 14) {
    throw std::invalid_argument("ant model must have nq 15, nv 14 with the free joint "
                                "'root' first, has nq " + std::to_string(m->nq) + ", nv " +
                                std::to_string(m->nv));
  }
  root_qpos_ = m->jnt_qposadr[root];
  root_dof_ = m->jnt_dofadr[root];
  torso_body_ = model.bodyId("torso");
  if (m->jnt_bodyid[root] != torso_body_) {
    throw std::invalid_argument("ant model: the free joint 'root' must move the torso");
  }
  checkActuators(model, name(), actuated_);
}

int Ant::observationDim() const { return 13 + 14 + 3; }

void Ant::observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const {
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  int k = 0;
  for (int i = root_qpos_ + 2; i < m->nq; ++i) out[k++] = d->qpos[i];
  for (int i = root_dof_; i < m->nv; ++i) out[k++] = d->qvel[i];
  for (int i = 0; i < 3; ++i) out[k++] = d->xpos[3 * torso_body_ + i];
}

double Ant::forwardPosition(const MujocoSim& sim) const {
  return sim.data()->qpos[root_qpos_];
}

bool Ant::healthy(const MujocoSim& sim) const {
  if (!sim.stateFinite()) return false;
  const double z = sim.data()->qpos[root_qpos_ + 2];
  return z >= z_low_ && z <= z_high_;
}

void Ant::setHealthyZRange(double low, double high) {
  checkZRange(name(), low, high);
  z_low_ = low;
  z_high_ = high;
}

}  // namespace cemrl
