#include "cemrl/model/elbo.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cemrl/data/transition_features.h"

namespace cemrl {

template <typename Scalar>
ElboTerms Elbo<Scalar>::compute(GmmEncoder<Scalar>& encoder, Decoder<Scalar>& decoder,
                                const nn::ConstRef<Scalar>& contexts,
                                const nn::ConstRef<Scalar>& mask,
                                const nn::ConstRef<Scalar>& targets,
                                const nn::ConstRef<Scalar>& eps, double w_state,
                                double w_reward, bool with_gradients,
                                const std::vector<int>* labels) {
  const DecoderConfig& dc = decoder.config();
  const int O = dc.obs_dim, A = dc.action_dim, D = dc.latent_dim, S = dc.state_dims;
  const int K = encoder.config().num_classes;
  const Eigen::Index B = mask.cols();
  // The targets are the encoder's features (the decoder reads their first 2O + A + 1 rows).
  if (targets.rows() != TransitionFeatures{O, A}.dim() ||
      targets.cols() != B || eps.rows() != K * D ||
      eps.cols() != B || encoder.config().latent_dim != D) {
    throw std::invalid_argument("Elbo::compute: targets/eps do not fit the models");
  }
  if (labels) {
    if (static_cast<Eigen::Index>(labels->size()) != B) {
      throw std::invalid_argument("Elbo::compute: one label per target needed");
    }
    for (int l : *labels) {
      if (l < -1 || l >= K) {
        throw std::invalid_argument("Elbo::compute: label " + std::to_string(l) +
                                    " is not a class in [0, " + std::to_string(K) + ") or -1");
      }
    }
  }

  encoder.forward(contexts, mask);
  const Mat& q = encoder.classProbs();
  const Mat& z = sample_.forward(encoder.means(), encoder.variances(), eps);

  // Every target is decoded once per class: column k*B + b.
  s_rep_.resize(O, K * B);
  a_rep_.resize(A, K * B);
  z_rep_.resize(D, K * B);
  state_target_.resize(S, K * B);
  reward_target_.resize(1, K * B);
  for (int k = 0; k < K; ++k) {
    s_rep_.middleCols(k * B, B) = targets.topRows(O);
    a_rep_.middleCols(k * B, B) = targets.middleRows(O, A);
    z_rep_.middleCols(k * B, B) = z.middleRows(k * D, D);
    state_target_.middleCols(k * B, B) = targets.middleRows(O + A + 1, S);
    reward_target_.middleCols(k * B, B) = targets.middleRows(O + A, 1);
  }
  decoder.forward(s_rep_, a_rep_, z_rep_);
  d_state_ = decoder.statePrediction() - state_target_;
  d_reward_ = decoder.rewardPrediction() - reward_target_;

  l_state_.resize(K, B);
  l_reward_.resize(K, B);
  kl_z_per_class_.resize(K, B);
  const Mat& kl = kl_z_.forward(encoder.means(), encoder.variances(), encoder.priorMean(),
                                encoder.priorStd());
  for (int k = 0; k < K; ++k) {
    l_state_.row(k) = Scalar(0.5) * d_state_.middleCols(k * B, B).colwise().squaredNorm();
    l_reward_.row(k) = Scalar(0.5) * d_reward_.middleCols(k * B, B).array().square().matrix();
    kl_z_per_class_.row(k) = kl.middleRows(k * D, D).colwise().sum();
  }
  // Per target: class weights (q, or one-hot of its label) and the class term (KL_y, or
  // the cross-entropy of its label).
  class_term_ = kl_y_.forward(q);
  class_weight_.setConstant(B, Scalar(beta_kl_));
  weight_ = q;
  const Scalar min_p = Scalar(kMinLabelProb);
  for (Eigen::Index b = 0; labels && b < B; ++b) {
    const int l = (*labels)[static_cast<size_t>(b)];
    if (l < 0) continue;
    weight_.col(b).setZero();
    weight_(l, b) = Scalar(1);
    class_term_(b) = -std::log(std::max(q(l, b), min_p));
    class_weight_(b) = Scalar(label_weight_);
  }

  ElboTerms terms;
  const Scalar ws = Scalar(w_state), wr = Scalar(w_reward), ak = Scalar(alpha_kl_),
               bk = Scalar(beta_kl_);  // labelled targets: overridden below
  const Mat per_class = ws * l_state_ + wr * l_reward_ + ak * kl_z_per_class_;
  const double inv_b = 1.0 / static_cast<double>(B);
  terms.loss = (weight_.cwiseProduct(per_class).colwise().sum().array() +
                class_weight_.cwiseProduct(class_term_).array())
                   .sum() *
               inv_b;
  terms.state_loss = weight_.cwiseProduct(l_state_).sum() * inv_b;
  terms.reward_loss = weight_.cwiseProduct(l_reward_).sum() * inv_b;
  terms.kl_z = weight_.cwiseProduct(kl_z_per_class_).sum() * inv_b;
  terms.kl_y = class_term_.sum() * inv_b;
  if (!with_gradients) return terms;

  const Scalar scale = Scalar(inv_b);
  // Decoder: d/d prediction of column (k, b) = w q_kb / B * residual.
  for (int k = 0; k < K; ++k) {
    for (Eigen::Index b = 0; b < B; ++b) {
      const Scalar w = weight_(k, b) * scale;
      d_state_.col(k * B + b) *= ws * w;
      d_reward_.col(k * B + b) *= wr * w;
    }
  }
  const Mat& d_z_rep = decoder.backward(d_state_, d_reward_);
  d_z_.resize(K * D, B);
  for (int k = 0; k < K; ++k) d_z_.middleRows(k * D, D) = d_z_rep.middleCols(k * B, B);
  sample_.backward(d_z_);

  d_kl_.resize(K * D, B);
  for (int k = 0; k < K; ++k) {
    d_kl_.middleRows(k * D, D) = (ak * scale * weight_.row(k)).replicate(D, 1);
  }
  kl_z_.backward(d_kl_);

  d_q_ = per_class * scale;
  d_q_ += kl_y_.backward(nn::RowVector<Scalar>::Constant(B, bk * scale));
  for (Eigen::Index b = 0; labels && b < B; ++b) {
    const int l = (*labels)[static_cast<size_t>(b)];
    if (l < 0) continue;
    // The weights are constants here: only the cross-entropy reaches q.
    d_q_.col(b).setZero();
    if (q(l, b) > min_p) d_q_(l, b) = -Scalar(label_weight_) * scale / q(l, b);
  }
  d_mu_ = sample_.meanGrad() + kl_z_.meanGrad();
  d_var_ = sample_.varianceGrad() + kl_z_.varianceGrad();
  encoder.backward(d_q_, d_mu_, d_var_);
  encoder.backwardPrior(kl_z_.priorMeanGrad(), kl_z_.priorStdGrad());
  return terms;
}

template class Elbo<float>;
template class Elbo<double>;

}  // namespace cemrl
