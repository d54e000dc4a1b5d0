#pragma once

#include "cemrl/env/planar_robot.h"

namespace cemrl {

// Planar half-cheetah. Observation as in the released CEMRL code (docs/training.md, Environments):
// qpos without rootx (8), torso position (3), qvel (9): 20 values.
class HalfCheetah : public PlanarRobot {
 public:
  explicit HalfCheetah(const MujocoModel& model);

  std::string name() const override { return "half_cheetah"; }
};

}  // namespace cemrl
