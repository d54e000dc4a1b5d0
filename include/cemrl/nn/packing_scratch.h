#pragma once

#include "cemrl/nn/types.h"

namespace cemrl::nn {

// Packing buffer `which` (0 or 1) of the calling thread, at least `size` scalars: the
// matrix products (Eigen's kernel and ours) pack into these, grown only when a larger
// block comes, so a training step at constant shapes does not touch the heap.
template <typename Scalar>
Scalar* packingScratch(int which, Index size) {
  thread_local Vector<Scalar> buffers[2];
  Vector<Scalar>& v = buffers[which];
  if (v.size() < size) v.resize(size);
  return v.data();
}

}  // namespace cemrl::nn
