#pragma once

#include <limits>

#include "cemrl/env/robot.h"

namespace cemrl {

// Planar hopper (models/hopper.xml). Observation in the layout of the half-cheetah
// (cemrl.md section 6): qpos without rootx (5), torso position (3), qvel (6): 14
// values. Healthy (model_facts.md) while the state is finite, |s[2:]| < 100 for
// s = (qpos, qvel) (everything but rootx and rootz positions), z > 0.7
// (z = qpos[rootz], the torso height) and |qpos[rooty]| < 0.2; the z range can be
// replaced.
class Hopper : public Robot {
 public:
  explicit Hopper(const MujocoSim& sim);

  std::string name() const override { return "hopper"; }
  int observationDim() const override;
  void observe(const MujocoSim& sim, Eigen::Ref<Eigen::VectorXd> out) const override;
  double forwardPosition(const MujocoSim& sim) const override;
  const std::vector<std::string>& actuatedJoints() const override { return actuated_; }
  std::string baseBody() const override { return "torso"; }
  int forwardPositionIndex() const override { return static_cast<int>(observed_qpos_.size()); }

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
  std::vector<int> observed_qpos_;
  std::vector<int> observed_qvel_;
  int rootx_qpos_ = 0;
  int rootz_qpos_ = 0;
  int rooty_qpos_ = 0;
  int torso_body_ = 0;
  double z_low_ = kDefaultZLow;
  double z_high_ = kDefaultZHigh;
  std::vector<std::string> actuated_;
};

}  // namespace cemrl
