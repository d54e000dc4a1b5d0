#pragma once

#include "cemrl/data/transition_features.h"
#include "cemrl/eigen_core.h"

namespace cemrl {

// The last T transitions of the running episode, as the encoder reads them at act
// time: the same layout as ReplayBuffer::gatherContexts for one window (oldest first,
// the most recent in the last column, padding at the front).
class ContextWindow {
 public:
  ContextWindow(int context_length, int obs_dim, int action_dim);

  // Episode start: the window empties.
  void clear();
  // Throws std::invalid_argument on wrong sizes or non-finite values; the window is
  // left as it was then.
  void push(const Eigen::Ref<const Eigen::VectorXf>& state,
            const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
            const Eigen::Ref<const Eigen::VectorXf>& next_state);

  int length() const { return count_; }
  int capacity() const { return T_; }
  int featureDim() const { return layout_.dim(); }
  // featureDim x T raw features and the T x 1 mask.
  const Eigen::MatrixXf& features() const { return features_; }
  const Eigen::MatrixXf& mask() const { return mask_; }

 private:
  int T_;
  TransitionFeatures layout_;
  int count_ = 0;
  Eigen::MatrixXf features_, mask_;
};

}  // namespace cemrl
