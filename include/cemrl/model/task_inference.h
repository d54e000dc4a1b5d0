#pragma once

#include "cemrl/eigen_core.h"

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
// transitions and the belief over it at every tick (no allocation once warm).
//
// A transition's factor depends on that transition alone, so the window keeps each
// transition's hidden features (the encoder's MLP up to its output layer) and a tick
// encodes only the transitions observed since the last infer(); the output layer and the
// fusion run over the whole window (GmmEncoder::encodeHidden / forwardFromHidden). With
// our float kernel in the build the belief has the bits of encoding the whole window at
// every tick (GmmEncoder::forward), at about 1/T of its matrix products; elsewhere it is
// equal to rounding.
class TaskInference {
 public:
  // Encoder and normaliser are borrowed: they must outlive this object and keep their
  // parameters while it lives (make a new one after a training step or a reload).
  TaskInference(GmmEncoder<float>& encoder, const Normalizer& normalizer, int obs_dim,
                int action_dim);

  void reset();
  // Throws std::invalid_argument on wrong sizes or non-finite values (ContextWindow::push);
  // the window and the belief stay as they were then.
  void observe(const Eigen::Ref<const Eigen::VectorXf>& state,
               const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
               const Eigen::Ref<const Eigen::VectorXf>& next_state);
  // Belief from the current window (the prior when it is empty).
  const Belief& infer();
  const ContextWindow& window() const { return window_; }

 private:
  GmmEncoder<float>& encoder_;
  const Normalizer& normalizer_;
  ContextWindow window_;
  Eigen::MatrixXf hidden_;  // hidden features, column k for the window's column k
  int pending_ = 0;         // the newest columns, not encoded yet
  Eigen::MatrixXf normalised_, fresh_hidden_;
  Belief belief_;
};

// Belief of window b from an encoder's last forward pass.
void readBelief(const GmmEncoder<float>& encoder, Eigen::Index b, int context_length,
                Belief& out);

}  // namespace cemrl
