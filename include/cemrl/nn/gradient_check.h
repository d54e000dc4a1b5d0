#pragma once

#include <algorithm>
#include <cmath>

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Finite-difference tools for checking hand-written backward passes (in double).
// numericalGradient perturbs each entry of x in place by +-h, evaluates the scalar
// loss() (which must read x), and returns the central differences; x is restored.
template <typename Loss>
Matrix<double> numericalGradient(Loss&& loss, Eigen::Ref<Matrix<double>> x, double h = 1e-6) {
  Matrix<double> g(x.rows(), x.cols());
  for (Index j = 0; j < x.cols(); ++j) {
    for (Index i = 0; i < x.rows(); ++i) {
      const double saved = x(i, j);
      x(i, j) = saved + h;
      const double up = loss();
      x(i, j) = saved - h;
      const double down = loss();
      x(i, j) = saved;
      g(i, j) = (up - down) / (2.0 * h);
    }
  }
  return g;
}

// max |analytic - numeric| / max(1, |numeric|): absolute error for small gradients,
// relative for large ones. Shapes must match (else +inf, so a check fails loudly).
inline double gradientError(const Eigen::Ref<const Matrix<double>>& analytic,
                            const Eigen::Ref<const Matrix<double>>& numeric) {
  if (analytic.rows() != numeric.rows() || analytic.cols() != numeric.cols())
    return INFINITY;
  double worst = 0.0;
  for (Index j = 0; j < numeric.cols(); ++j)
    for (Index i = 0; i < numeric.rows(); ++i) {
      const double e =
          std::abs(analytic(i, j) - numeric(i, j)) / std::max(1.0, std::abs(numeric(i, j)));
      if (std::isnan(e)) return e;  // a NaN gradient must fail any bound
      worst = std::max(worst, e);
    }
  return worst;
}

}  // namespace cemrl::nn
