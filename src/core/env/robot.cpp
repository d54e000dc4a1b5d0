#include "cemrl/env/robot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cemrl/env/ant.h"
#include "cemrl/env/half_cheetah.h"
#include "cemrl/env/hopper.h"
#include "cemrl/env/walker2d.h"

namespace cemrl {

void Robot::setHealthyZRange(double /*low*/, double /*high*/) {
  throw std::invalid_argument("robot '" + name() + "' has no healthy-state check "
                              "(healthy_z_range does not apply)");
}

void Robot::checkZRange(const std::string& robot, double low, double high) {
  if (std::isnan(low) || std::isnan(high) || !(low < high)) {
    throw std::invalid_argument(robot + ": healthy_z_range needs low < high, got [" +
                                std::to_string(low) + ", " + std::to_string(high) + "]");
  }
}

double Robot::healthyZLow() const { return -std::numeric_limits<double>::infinity(); }
double Robot::healthyZHigh() const { return std::numeric_limits<double>::infinity(); }

std::unique_ptr<Robot> makeRobot(const std::string& name, const MujocoModel& model) {
  if (name == "half_cheetah") return std::make_unique<HalfCheetah>(model);
  if (name == "walker2d") return std::make_unique<Walker2d>(model);
  if (name == "hopper") return std::make_unique<Hopper>(model);
  if (name == "ant") return std::make_unique<Ant>(model);
  throw std::invalid_argument("unknown robot '" + name +
                              "' (known: half_cheetah, walker2d, hopper, ant)");
}

double clippedContactForceSquares(MujocoSim& sim) {
  const mjModel* m = sim.model();
  mjData* d = sim.data();
  mj_rnePostConstraint(m, d);
  double sum = 0.0;
  for (int i = 0; i < 6 * m->nbody; ++i) {
    const double f = std::clamp(static_cast<double>(d->cfrc_ext[i]), -1.0, 1.0);
    sum += f * f;
  }
  return sum;
}

void checkActuators(const MujocoModel& model, const std::string& robot,
                    const std::vector<std::string>& joints) {
  const mjModel* m = model.get();
  if (m->nu != static_cast<int>(joints.size())) {
    throw std::invalid_argument(robot + " model must have " + std::to_string(joints.size()) +
                                " actuators, has " + std::to_string(m->nu));
  }
  for (int i = 0; i < m->nu; ++i) {
    if (m->actuator_trntype[i] != mjTRN_JOINT || m->actuator_trnid[2 * i] != model.jointId(joints[i])) {
      throw std::invalid_argument(robot + " actuator " + std::to_string(i) +
                                  " does not drive joint " + joints[i]);
    }
  }
}

}  // namespace cemrl
