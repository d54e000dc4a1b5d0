#pragma once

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
  double kl_y = 0;         // KL(q(y|c) || uniform), batch mean
};

// The negative ELBO of paper eq. 10 for a batch of target transitions with their
// contexts, and its gradient into the encoder and the decoder:
//   -ELBO = sum_k q_k [w_s L_state^(k) + w_r L_reward^(k) + alpha_KL KL_z^(k)]
//           + beta_KL KL_y,
// with z^(k) = mu_k + sqrt(var_k) eps_k for every class k (reparameterised). w_s, w_r
// are the adaptive loss weights (1 in the paper's plain form).
template <typename Scalar>
class Elbo {
 public:
  using Mat = nn::Matrix<Scalar>;

  Elbo(double alpha_kl, double beta_kl) : alpha_kl_(alpha_kl), beta_kl_(beta_kl) {}

  // targets: normalised [s, a, r, s'] of the B targets (featureDim x B); eps: standard
  // normal noise (K*D) x B. With `with_gradients` the parameter gradients of encoder and
  // decoder are accumulated (zero them before).
  ElboTerms compute(GmmEncoder<Scalar>& encoder, Decoder<Scalar>& decoder,
                    const nn::ConstRef<Scalar>& contexts, const nn::ConstRef<Scalar>& mask,
                    const nn::ConstRef<Scalar>& targets, const nn::ConstRef<Scalar>& eps,
                    double w_state, double w_reward, bool with_gradients);

 private:
  double alpha_kl_, beta_kl_;
  nn::GaussianSample<Scalar> sample_;
  nn::GaussianKl<Scalar> kl_z_;
  nn::CategoricalKl<Scalar> kl_y_;
  Mat s_rep_, a_rep_, z_rep_, state_target_, reward_target_;
  Mat l_state_, l_reward_, kl_z_per_class_;  // K x B
  Mat d_state_, d_reward_, d_z_, d_q_, d_kl_, d_mu_, d_var_;
};

}  // namespace cemrl
