#include "cemrl/data/context_window.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cemrl {

ContextWindow::ContextWindow(int context_length, int obs_dim, int action_dim)
    : T_(context_length), layout_{obs_dim, action_dim} {
  if (T_ < 1) throw std::invalid_argument("ContextWindow: context length must be >= 1");
  features_ = Eigen::MatrixXf::Zero(featureDim(), T_);
  mask_ = Eigen::MatrixXf::Zero(T_, 1);
}

void ContextWindow::clear() {
  count_ = 0;
  features_.setZero();
  mask_.setZero();
}

void ContextWindow::push(const Eigen::Ref<const Eigen::VectorXf>& state,
                         const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
                         const Eigen::Ref<const Eigen::VectorXf>& next_state) {
  const int obs = layout_.obs_dim, act = layout_.action_dim;
  if (state.size() != obs || next_state.size() != obs || action.size() != act) {
    throw std::invalid_argument("ContextWindow::push: expected " + std::to_string(obs) + "/" +
                                std::to_string(act) + " entries, got " +
                                std::to_string(state.size()) + "/" + std::to_string(action.size()));
  }
  if (!state.allFinite() || !action.allFinite() || !next_state.allFinite() ||
      !std::isfinite(reward)) {
    throw std::invalid_argument("ContextWindow::push: non-finite values");
  }
  // Shift left by one column (T is small, 10-32): cheaper than index juggling later.
  for (int k = 0; k + 1 < T_; ++k) features_.col(k) = features_.col(k + 1);
  for (int k = 0; k + 1 < T_; ++k) mask_(k, 0) = mask_(k + 1, 0);
  layout_.write(features_.col(T_ - 1), state, action, reward, next_state);
  mask_(T_ - 1, 0) = 1.0f;
  if (count_ < T_) ++count_;
}

}  // namespace cemrl
