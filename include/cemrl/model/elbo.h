#pragma once

#include <vector>

#include "cemrl/model/decoder.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/nn/categorical_kl.h"
#include "cemrl/nn/gaussian_kl.h"
#include "cemrl/nn/gaussian_sample.h"

namespace cemrl {

struct ElboTerms {
  double loss = 0;         // -ELBO, batch mean (what is minimised)
  double state_loss = 0;   // E_q[0.5 ||s_hat - s'||^2], batch mean, unweighted
  double reward_loss = 0;  // E_q[0.5 (r_hat - r)^2], batch mean, unweighted
  double kl_z = 0;         // E_q[KL(q(z|c,k) || p(z|k))], batch mean
  double kl_y = 0;         // KL(q(y|c) || uniform), batch mean (labelled targets: -log q(label|c))
};

// The negative ELBO of paper eq. 10 for a batch of target transitions with their
// contexts, and its gradient into the encoder and the decoder:
//   -ELBO = sum_k q_k [w_s L_state^(k) + w_r L_reward^(k) + alpha_KL KL_z^(k)]
//           + beta_KL KL_y,
// with z^(k) = mu_k + sqrt(var_k) eps_k for every class k (reparameterised). w_s, w_r
// are the adaptive loss weights (1 in the paper's plain form).
// Class supervision (the released code's component_constraint_learning), for targets
// whose base task l is known: the class weights q_k become one-hot(l) and beta_KL KL_y
// becomes label_weight * (-log q_l), so the class head learns the base task as a
// classifier and each class's z and the decoder learn only from their own base task.
// (The released code weights the cross-entropy by beta_KL; at the mixed-task config's
// 1e-2 the classes then stay mixed between rollover and stand-up, at 1 they separate.)
template <typename Scalar>
class Elbo {
 public:
  using Mat = nn::Matrix<Scalar>;

  Elbo(double alpha_kl, double beta_kl, double label_weight = 1.0)
      : alpha_kl_(alpha_kl), beta_kl_(beta_kl), label_weight_(label_weight) {}

  // targets: the B targets' normalised context features (featureDim x B); eps: standard
  // normal noise (K*D) x B. With `with_gradients` the parameter gradients of encoder and
  // decoder are accumulated (zero them before). labels: nullptr, or per target its base
  // task in [0, K) or -1 (unknown: the unsupervised terms); throws on other values.
  ElboTerms compute(GmmEncoder<Scalar>& encoder, Decoder<Scalar>& decoder,
                    const nn::ConstRef<Scalar>& contexts, const nn::ConstRef<Scalar>& mask,
                    const nn::ConstRef<Scalar>& targets, const nn::ConstRef<Scalar>& eps,
                    double w_state, double w_reward, bool with_gradients,
                    const std::vector<int>* labels = nullptr);

  // Floor on q_l inside the cross-entropy: a class the encoder rules out entirely gives a
  // large but finite loss and gradient.
  static constexpr double kMinLabelProb = 1e-6;

 private:
  double alpha_kl_, beta_kl_, label_weight_;
  nn::GaussianSample<Scalar> sample_;
  nn::GaussianKl<Scalar> kl_z_;
  nn::CategoricalKl<Scalar> kl_y_;
  Mat s_rep_, a_rep_, z_rep_, state_target_, reward_target_;
  Mat l_state_, l_reward_, kl_z_per_class_, weight_;  // K x B
  nn::RowVector<Scalar> class_term_, class_weight_;  // per target
  Mat d_state_, d_reward_, d_z_, d_q_, d_kl_, d_mu_, d_var_;
};

}  // namespace cemrl
