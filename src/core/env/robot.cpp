#include "cemrl/env/robot.h"

#include <stdexcept>

#include "cemrl/env/half_cheetah.h"

namespace cemrl {

std::unique_ptr<Robot> makeRobot(const std::string& name, const MujocoSim& sim) {
  if (name == "half_cheetah") return std::make_unique<HalfCheetah>(sim);
  throw std::invalid_argument("unknown robot '" + name + "' (known: half_cheetah)");
}

}  // namespace cemrl
