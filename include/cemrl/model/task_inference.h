#pragma once

#include <Eigen/Core>

#include "cemrl/data/context_window.h"
#include "cemrl/data/normalizer.h"
#include "cemrl/model/gmm_encoder.h"

namespace cemrl {

// The belief about the current task, as the inference node publishes it.
struct Belief {
  Eigen::VectorXf class_probs;  // K
  int most_likely_class = 0;
  Eigen::VectorXf z;            // D: mean of the most likely class, what the policy uses
  Eigen::VectorXf z_variance;   // D
  Eigen::VectorXf means;        // K*D, row k*D + d
  Eigen::VectorXf variances;    // K*D
  int context_length = 0;
};

// Online task inference for one running episode: the context window of the last T
// transitions, normalised and encoded at every tick (batch 1, no allocation once warm).
class TaskInference {
 public:
  // Encoder and normaliser are borrowed: they must outlive this object.
  TaskInference(GmmEncoder<float>& encoder, const Normalizer& normalizer, int obs_dim,
                int action_dim);

  void reset() { window_.clear(); }
  void observe(const Eigen::Ref<const Eigen::VectorXf>& state,
               const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
               const Eigen::Ref<const Eigen::VectorXf>& next_state) {
    window_.push(state, action, reward, next_state);
  }
  // Belief from the current window (the prior when it is empty).
  const Belief& infer();
  const ContextWindow& window() const { return window_; }

 private:
  GmmEncoder<float>& encoder_;
  const Normalizer& normalizer_;
  ContextWindow window_;
  Eigen::MatrixXf normalised_;
  Belief belief_;
};

// Belief of window b from an encoder's last forward pass.
void readBelief(const GmmEncoder<float>& encoder, Eigen::Index b, int context_length,
                Belief& out);

}  // namespace cemrl
