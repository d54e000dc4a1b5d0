#include "cemrl/env/walker2d.h"

#include <cmath>

namespace cemrl {

namespace {
const std::vector<std::string> kJoints = {"rootx",           "rootz",           "rooty",
                                          "thigh_joint",     "leg_joint",       "foot_joint",
                                          "thigh_left_joint", "leg_left_joint", "foot_left_joint"};
}

Walker2d::Walker2d(const MujocoModel& model) : PlanarRobot(model, "walker2d", kJoints) {}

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
