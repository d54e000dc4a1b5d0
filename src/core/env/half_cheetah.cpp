#include "cemrl/env/half_cheetah.h"

namespace cemrl {

HalfCheetah::HalfCheetah(const MujocoModel& model)
    : PlanarRobot(model, "half_cheetah",
                  {"rootx", "rootz", "rooty", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"}) {}

}  // namespace cemrl
