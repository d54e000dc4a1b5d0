#pragma once

#include <vector>

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// A view of one parameter tensor and its gradient, so that optimisers, Polyak averaging
// and checkpoints can walk any layer's parameters generically. The pointers stay valid
// while the owning layer lives (moving a layer keeps them: Eigen moves its heap buffer);
// a copied layer has its own parameters, so take its list again.
template <typename Scalar>
struct Param {
  using Map = Eigen::Map<Matrix<Scalar>>;

  Scalar* value = nullptr;
  Scalar* grad = nullptr;
  Index rows = 0;
  Index cols = 0;

  Index size() const { return rows * cols; }
  Map valueMap() const { return Map(value, rows, cols); }
  Map gradMap() const { return Map(grad, rows, cols); }
};

template <typename Scalar>
using ParamList = std::vector<Param<Scalar>>;

template <typename Scalar>
void zeroGrads(const ParamList<Scalar>& params) {
  for (const auto& p : params) p.gradMap().setZero();
}

template <typename Scalar>
Index parameterCount(const ParamList<Scalar>& params) {
  Index n = 0;
  for (const auto& p : params) n += p.size();
  return n;
}

// Appends src to dst (e.g. encoder and decoder trained by one optimiser).
template <typename Scalar>
void appendParams(ParamList<Scalar>& dst, const ParamList<Scalar>& src) {
  dst.insert(dst.end(), src.begin(), src.end());
}

}  // namespace cemrl::nn
