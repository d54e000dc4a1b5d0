#include "cemrl_ros/belief_conversions.h"

#include <cmath>

namespace cemrl_ros {

namespace {

void copyVector(const Eigen::VectorXf& in, std::vector<float>& out) {
  out.assign(in.data(), in.data() + in.size());
}

std::string sizeError(const char* what, size_t got, int expected) {
  return std::string(what) + " has " + std::to_string(got) + " entries, expected " +
         std::to_string(expected);
}

// Copies doubles into floats; false if any converted value is not finite.
bool toFloats(const std::vector<double>& in, Eigen::VectorXf& out) {
  out.resize(static_cast<Eigen::Index>(in.size()));
  for (size_t i = 0; i < in.size(); ++i)
    out[static_cast<Eigen::Index>(i)] = static_cast<float>(in[i]);
  return out.allFinite();
}

}  // namespace

void toMsg(const cemrl::Belief& belief, TaskBelief& out) {
  copyVector(belief.class_probs, out.class_probs);
  out.most_likely_class = static_cast<uint32_t>(belief.most_likely_class);
  copyVector(belief.z, out.z);
  copyVector(belief.z_variance, out.z_variance);
  copyVector(belief.means, out.class_means);
  copyVector(belief.variances, out.class_variances);
  out.context_length = static_cast<uint32_t>(belief.context_length);
}

bool beliefFromMsg(const TaskBelief& msg, int num_classes, int latent_dim, Eigen::VectorXf& z,
                   std::string& reason) {
  const int kd = num_classes * latent_dim;
  if (static_cast<int>(msg.class_probs.size()) != num_classes) {
    reason = sizeError("class_probs", msg.class_probs.size(), num_classes);
  } else if (static_cast<int>(msg.z.size()) != latent_dim) {
    reason = sizeError("z", msg.z.size(), latent_dim);
  } else if (static_cast<int>(msg.z_variance.size()) != latent_dim) {
    reason = sizeError("z_variance", msg.z_variance.size(), latent_dim);
  } else if (static_cast<int>(msg.class_means.size()) != kd) {
    reason = sizeError("class_means", msg.class_means.size(), kd);
  } else if (static_cast<int>(msg.class_variances.size()) != kd) {
    reason = sizeError("class_variances", msg.class_variances.size(), kd);
  } else if (msg.most_likely_class >= static_cast<uint32_t>(num_classes)) {
    reason = "most_likely_class " + std::to_string(msg.most_likely_class) + " out of range";
  } else {
    const Eigen::Map<const Eigen::VectorXf> in(msg.z.data(), latent_dim);
    if (!in.allFinite()) {
      reason = "z has NaN or inf entries";
      return false;
    }
    z = in;
    return true;
  }
  return false;
}

bool transitionFromMsg(const Transition& msg, int obs_dim, int action_dim, TransitionInput& out,
                       std::string& reason) {
  if (static_cast<int>(msg.state.size()) != obs_dim) {
    reason = sizeError("state", msg.state.size(), obs_dim);
    return false;
  }
  if (static_cast<int>(msg.next_state.size()) != obs_dim) {
    reason = sizeError("next_state", msg.next_state.size(), obs_dim);
    return false;
  }
  if (static_cast<int>(msg.action.size()) != action_dim) {
    reason = sizeError("action", msg.action.size(), action_dim);
    return false;
  }
  out.reward = static_cast<float>(msg.reward);
  if (!toFloats(msg.state, out.state) || !toFloats(msg.action, out.action) ||
      !toFloats(msg.next_state, out.next_state) || !std::isfinite(out.reward)) {
    reason = "NaN or inf (as float) in state, action, reward or next_state";
    return false;
  }
  return true;
}

}  // namespace cemrl_ros
