#pragma once

#include <vector>

#include "cemrl/model/cemrl_model.h"

namespace cemrl {

// Sets `target`'s policy weights to the mean of the policies in `models` (target may be
// one of them); the encoder, normaliser, decoder and critics stay target's own.
// Why: late in a run the deterministic policy's return moves a lot from one epoch to the
// next; a mean of the last few epochs' policies is one way to smooth that. Throws
// std::invalid_argument for no models or a model of another config (its networks and
// its z would not be the target's).
void averagePolicies(CemrlModel& target, const std::vector<const CemrlModel*>& models);

}  // namespace cemrl
