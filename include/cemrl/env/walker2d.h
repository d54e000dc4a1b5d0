#pragma once

#include "cemrl/env/planar_robot.h"

namespace cemrl {

// Planar walker2d (models/walker2d.xml). Observation in the layout of the half-cheetah
// (docs/training.md, Environments): qpos without rootx (8), torso position (3), qvel (9): 20
// values. Healthy while 0.8 < z < 2 (z = qpos[rootz], the torso height) and
// |qpos[rooty]| < 1 (model_facts.md); the z range can be replaced.
class Walker2d : public PlanarRobot {
 public:
  explicit Walker2d(const MujocoModel& model);

  std::string name() const override { return "walker2d"; }

  bool hasHealthCheck() const override { return true; }
  bool healthy(const MujocoSim& sim) const override;
  void setHealthyZRange(double low, double high) override;
  double healthyZLow() const override { return z_low_; }
  double healthyZHigh() const override { return z_high_; }

  static constexpr double kDefaultZLow = 0.8;   // m, exclusive
  static constexpr double kDefaultZHigh = 2.0;  // m, exclusive
  static constexpr double kMaxAngle = 1.0;      // rad, |torso angle| below this

 private:
  double z_low_ = kDefaultZLow;
  double z_high_ = kDefaultZHigh;
};

}  // namespace cemrl
