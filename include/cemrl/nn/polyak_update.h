#pragma once

#include "cemrl/nn/param.h"

namespace cemrl::nn {

// Soft target update target <- tau * source + (1 - tau) * target, tensor by tensor
// (SAC target critics, tau = 5e-3). The two lists must have the same number of tensors
// with equal shapes, and tau must lie in [0, 1]; otherwise std::invalid_argument.
template <typename Scalar>
void polyakUpdate(const ParamList<Scalar>& target, const ParamList<Scalar>& source, Scalar tau);

}  // namespace cemrl::nn
