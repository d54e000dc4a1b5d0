#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Our own draws instead of std::uniform_real_distribution / normal_distribution, whose
// algorithms are implementation-defined: the same seed then gives the same weights and
// noise with any standard library.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;  // 53 random bits in [0, 1)
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

// Standard normal by Box-Muller (one value per call; simple, deterministic).
inline double standardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: log is finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

template <typename Derived>
void fillUniform(Eigen::DenseBase<Derived>& m, std::mt19937_64& rng, double lo, double hi) {
  for (Index j = 0; j < m.cols(); ++j)
    for (Index i = 0; i < m.rows(); ++i)
      m(i, j) = static_cast<typename Derived::Scalar>(uniform(rng, lo, hi));
}

template <typename Derived>
void fillNormal(Eigen::DenseBase<Derived>& m, std::mt19937_64& rng) {
  for (Index j = 0; j < m.cols(); ++j)
    for (Index i = 0; i < m.rows(); ++i)
      m(i, j) = static_cast<typename Derived::Scalar>(standardNormal(rng));
}

}  // namespace cemrl::nn
