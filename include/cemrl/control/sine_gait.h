#pragma once

#include <vector>

#include "cemrl/eigen_core.h"

namespace cemrl {

// An open-loop gait, a_i(t) = amplitude * sin(2 pi f t + phase_i): something that moves
// the robot before any policy is trained, and a trivial responder for tests and
// benchmarks. It knows nothing about the task.
class SineGait {
 public:
  // Throws std::invalid_argument for an empty phase list, a non-positive frequency or an
  // amplitude outside [0, 1].
  SineGait(double frequency_hz, double amplitude, std::vector<double> phases);

  // The half-cheetah's bound (grid-searched: about 1.6 m/s) for any number of joints: the
  // first half at phase 0, the second half a quarter cycle behind. 6 joints give
  // {0, 0, 0, pi/2, pi/2, pi/2}.
  static std::vector<double> defaultPhases(int joints);

  int actionDim() const { return static_cast<int>(phases_.size()); }
  double frequency() const { return frequency_hz_; }
  double amplitude() const { return amplitude_; }
  const std::vector<double>& phases() const { return phases_; }
  void action(double time, Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  double frequency_hz_;
  double amplitude_;
  std::vector<double> phases_;
};

}  // namespace cemrl
