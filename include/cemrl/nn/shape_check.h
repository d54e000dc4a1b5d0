#pragma once

#include <stdexcept>
#include <string>

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Shape errors are programming errors that would otherwise read out of bounds inside
// Eigen (asserts are off in Release), so every public entry point checks and throws
// std::invalid_argument naming the layer and both shapes.
inline std::string shapeString(Index rows, Index cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

[[noreturn]] inline void throwShape(const char* layer, const std::string& what) {
  throw std::invalid_argument(std::string(layer) + ": " + what);
}

// expected_cols < 0 means "any number of columns".
inline void requireShape(const char* layer, const char* arg, Index rows, Index cols,
                         Index expected_rows, Index expected_cols) {
  if (rows != expected_rows || (expected_cols >= 0 && cols != expected_cols)) {
    throwShape(layer, std::string(arg) + " is " + shapeString(rows, cols) + ", expected " +
                          (expected_cols >= 0 ? shapeString(expected_rows, expected_cols)
                                              : std::to_string(expected_rows) + " x B"));
  }
}

template <typename A, typename B>
void requireSameShape(const char* layer, const char* name_a, const A& a, const char* name_b,
                      const B& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    throwShape(layer, std::string(name_a) + " is " + shapeString(a.rows(), a.cols()) +
                          " but " + name_b + " is " + shapeString(b.rows(), b.cols()));
  }
}

}  // namespace cemrl::nn
