#pragma once

#include <limits>

#include "cemrl/env/planar_robot.h"

namespace cemrl {

// Planar hopper (models/hopper.xml). Observation in the layout of the half-cheetah
// (docs/training.md, Environments): qpos without rootx (5), torso position (3), qvel (6): 14
// values. Healthy (model_facts.md) while the state is finite, |s[2:]| < 100 for
// s = (qpos, qvel) (everything but rootx and rootz positions), z > 0.7
// (z = qpos[rootz], the torso height) and |qpos[rooty]| < 0.2; the z range can be
// replaced.
class Hopper : public PlanarRobot {
 public:
  explicit Hopper(const MujocoModel& model);

  std::string name() const override { return "hopper"; }

  bool hasHealthCheck() const override { return true; }
  bool healthy(const MujocoSim& sim) const override;
  void setHealthyZRange(double low, double high) override;
  double healthyZLow() const override { return z_low_; }
  double healthyZHigh() const override { return z_high_; }

  static constexpr double kDefaultZLow = 0.7;  // m, exclusive
  static constexpr double kDefaultZHigh = std::numeric_limits<double>::infinity();
  static constexpr double kMaxAngle = 0.2;     // rad, |torso angle| below this
  static constexpr double kMaxState = 100.0;   // |s[2:]| below this

 private:
  double z_low_ = kDefaultZLow;
  double z_high_ = kDefaultZHigh;
};

}  // namespace cemrl
