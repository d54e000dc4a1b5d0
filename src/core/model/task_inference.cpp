#include "cemrl/model/task_inference.h"

namespace cemrl {

TaskInference::TaskInference(GmmEncoder<float>& encoder, const Normalizer& normalizer,
                             int obs_dim, int action_dim)
    : encoder_(encoder),
      normalizer_(normalizer),
      window_(encoder.config().context_length, obs_dim, action_dim) {}

const Belief& TaskInference::infer() {
  normalised_ = window_.features();
  normalizer_.applyMasked(normalised_, window_.mask());
  encoder_.forward(normalised_, window_.mask());
  readBelief(encoder_, 0, window_.length(), belief_);
  return belief_;
}

void readBelief(const GmmEncoder<float>& encoder, Eigen::Index b, int context_length,
                Belief& out) {
  const int D = encoder.config().latent_dim;
  out.class_probs = encoder.classProbs().col(b);
  out.most_likely_class = encoder.mostLikelyClass(b);
  out.means = encoder.means().col(b);
  out.variances = encoder.variances().col(b);
  out.z = out.means.segment(out.most_likely_class * D, D);
  out.z_variance = out.variances.segment(out.most_likely_class * D, D);
  out.context_length = context_length;
}

}  // namespace cemrl
