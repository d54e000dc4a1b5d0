#include "cemrl/control/sine_gait.h"

#include <cmath>
#include <stdexcept>

namespace cemrl {

SineGait::SineGait(double frequency_hz, double amplitude, std::vector<double> phases)
    : frequency_hz_(frequency_hz), amplitude_(amplitude), phases_(std::move(phases)) {
  if (phases_.empty()) throw std::invalid_argument("SineGait needs at least one phase");
  if (!(frequency_hz_ > 0)) throw std::invalid_argument("SineGait frequency must be > 0");
  if (!(amplitude_ >= 0 && amplitude_ <= 1)) {
    throw std::invalid_argument("SineGait amplitude must be in [0, 1]");
  }
}

std::vector<double> SineGait::defaultPhases(int joints) {
  if (joints < 1) throw std::invalid_argument("SineGait needs at least one joint");
  std::vector<double> phases(joints, 0.0);
  for (int i = joints / 2; i < joints; ++i) phases[i] = M_PI / 2;
  return phases;
}

void SineGait::action(double time, Eigen::Ref<Eigen::VectorXd> out) const {
  if (out.size() != actionDim()) {
    throw std::invalid_argument("SineGait: output has " + std::to_string(out.size()) +
                                " entries, expected " + std::to_string(actionDim()));
  }
  const double omega = 2.0 * M_PI * frequency_hz_;
  for (int i = 0; i < actionDim(); ++i) out[i] = amplitude_ * std::sin(omega * time + phases_[i]);
}

}  // namespace cemrl
