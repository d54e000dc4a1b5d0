#include "cemrl/model/task_inference.h"

#include <algorithm>
#include <cstring>

namespace cemrl {

TaskInference::TaskInference(GmmEncoder<float>& encoder, const Normalizer& normalizer,
                             int obs_dim, int action_dim)
    : encoder_(encoder),
      normalizer_(normalizer),
      window_(encoder.config().context_length, obs_dim, action_dim),
      hidden_(Eigen::MatrixXf::Zero(encoder.lastHiddenWidth(), window_.capacity())) {}

void TaskInference::reset() {
  window_.clear();
  hidden_.setZero();  // padding: never read by the fusion, kept finite
  pending_ = 0;
}

void TaskInference::observe(const Eigen::Ref<const Eigen::VectorXf>& state,
                            const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
                            const Eigen::Ref<const Eigen::VectorXf>& next_state) {
  window_.push(state, action, reward, next_state);
  // The same shift as the window's (oldest column out, the new one, encoded later, last)
  // rather than a ring: the output layer's product then sees every transition at the
  // column it has in the whole window, which is where its rounding was taken.
  const Eigen::Index h = hidden_.rows(), t = hidden_.cols();
  std::memmove(hidden_.data(), hidden_.data() + h, sizeof(float) * h * (t - 1));
  pending_ = std::min(pending_ + 1, window_.capacity());
}

const Belief& TaskInference::infer() {
  if (pending_ > 0) {
    normalised_ = window_.features().rightCols(pending_);
    normalizer_.apply(normalised_);
    encoder_.encodeHidden(normalised_, window_.capacity(), fresh_hidden_);
    hidden_.rightCols(pending_) = fresh_hidden_;
    pending_ = 0;
  }
  encoder_.forwardFromHidden(hidden_, window_.mask());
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
