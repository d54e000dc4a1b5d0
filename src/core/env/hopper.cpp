#include "cemrl/env/hopper.h"

#include <cmath>

namespace cemrl {

namespace {
const std::vector<std::string> kJoints = {"rootx",       "rootz",     "rooty",
                                          "thigh_joint", "leg_joint", "foot_joint"};
}

Hopper::Hopper(const MujocoModel& model) : PlanarRobot(model, "hopper", kJoints) {}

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
