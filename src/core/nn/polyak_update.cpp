#include "cemrl/nn/polyak_update.h"

#include <string>

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
void polyakUpdate(const ParamList<Scalar>& target, const ParamList<Scalar>& source, Scalar tau) {
  if (target.size() != source.size())
    throwShape("polyakUpdate", "target has " + std::to_string(target.size()) +
                                   " tensors, source " + std::to_string(source.size()));
  if (!(tau >= Scalar(0) && tau <= Scalar(1)))
    throw std::invalid_argument("polyakUpdate: tau = " + std::to_string(tau) +
                                " is outside [0, 1]");
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (target[i].rows != source[i].rows || target[i].cols != source[i].cols)
      throwShape("polyakUpdate", "tensor " + std::to_string(i) + ": target is " +
                                     shapeString(target[i].rows, target[i].cols) +
                                     ", source " + shapeString(source[i].rows, source[i].cols));
  }
  for (std::size_t i = 0; i < target.size(); ++i) {
    auto t = target[i].valueMap();
    t = tau * source[i].valueMap() + (Scalar(1) - tau) * t;
  }
}

template void polyakUpdate<float>(const ParamList<float>&, const ParamList<float>&, float);
template void polyakUpdate<double>(const ParamList<double>&, const ParamList<double>&, double);

}  // namespace cemrl::nn
