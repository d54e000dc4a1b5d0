#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <memory>

#include "cemrl/config/sac_config.h"
#include "cemrl/nn/adam.h"
#include "cemrl/nn/mlp.h"
#include "cemrl/nn/param.h"
#include "cemrl/nn/tanh_gaussian.h"
#include "cemrl/nn/task_pair.h"
#include "cemrl/nn/types.h"

namespace cemrl {

// One minibatch, one column per sample. not_done = 1 - done, where a time-limit
// truncation is NOT done (keep 1 there: the state after it still has a value).
template <typename Scalar>
struct SacBatch {
  nn::Matrix<Scalar> obs;       // O x B
  nn::Matrix<Scalar> z;         // D x B
  nn::Matrix<Scalar> action;    // A x B, in [-1, 1]
  nn::Matrix<Scalar> reward;    // 1 x B
  nn::Matrix<Scalar> next_obs;  // O x B
  nn::Matrix<Scalar> next_z;    // D x B
  nn::Matrix<Scalar> not_done;  // 1 x B

  // Sizes every matrix for batch_size samples (contents undefined), so that a sampler
  // can fill the same batch object every step without allocating.
  void resize(const SacConfig& config, nn::Index batch_size);
  nn::Index size() const { return obs.cols(); }
};

// Diagnostics of one update (double whatever Scalar is). Critic losses are
// 0.5 * mean((Q - y)^2): half of rlkit's nn.MSELoss value; Adam's step is the same up to
// its eps, since Adam is invariant to a constant loss scale.
struct SacLosses {
  double q1_loss = 0.0;
  double q2_loss = 0.0;
  double policy_loss = 0.0;  // mean(alpha * log pi - min(Q1, Q2)) at a ~ pi(.|s)
  double alpha_loss = 0.0;   // -log_alpha * mean(log pi + target_entropy), before its step
  double alpha = 0.0;        // the temperature used by this update (after its step)
  double q1_mean = 0.0;      // mean Q1(s, z, a) over the batch's actions
  double q2_mean = 0.0;
  double q_target_mean = 0.0;  // mean y
  double log_pi_mean = 0.0;    // mean log pi(a|s, z), a ~ pi (minus the policy entropy)
};

// Soft actor-critic (Haarnoja et al. 2018, with automatic entropy tuning) on inputs
// [s, z]: a tanh-Gaussian policy pi(a | s, z), twin critics Q1, Q2 (s, z, a) with Polyak-
// averaged target copies, and a learned temperature alpha = exp(log_alpha).
//
// update() follows rlkit's SACTrainer as CEMRL's released code used it:
//   1. a ~ pi(.|s, z) (reparameterised, noise eps), log pi;
//   2. temperature: loss -log_alpha * mean(log pi + target_entropy), Adam step on
//      log_alpha; the stepped alpha = exp(log_alpha) is used in 3 and 4;
//   3. actor loss mean(alpha log pi - min(Q1, Q2)(s, z, a)); its gradient reaches the
//      policy through a via the critics' input gradient, computed in buffers of our own
//      (the critics' parameter grads are not touched by this loss);
//   4. critic target y = r + gamma * not_done * (min(Q1', Q2')(s', z', a')
//      - alpha log pi(a'|s', z')), a' ~ pi(.|s', z') (noise eps'), no gradient through y;
//      losses 0.5 mean((Q_i - y)^2);
//   5. Adam steps: policy, Q1, Q2. Every gradient above was computed from the parameters
//      as they were at the start of the update, as in current rlkit. (The released code
//      stepped the critics before the actor's backward pass; the PyTorch of its time then
//      backpropagated the actor loss through the already-stepped critic weights, newer
//      PyTorch rejects that in-place change.)
//   6. Polyak: target <- tau * critic + (1 - tau) * target, from the stepped critics.
// The rng draws eps (A x B) then eps' (A x B), column by column.
// With threads = 2 the critics' work (and a' with the target critics) runs beside the
// policy's on a second thread, the same arithmetic in the same order per network: the
// same bits as one thread, 1.7-1.9x faster on two free cores (bench/learning_bench).
//
// Not copyable (the optimisers point into the networks); movable.
// At constant batch size neither update() nor act() touches the heap, and act() keeps
// its own buffers, so acting at B = 1 between updates at B = 256 reallocates nothing.
template <typename Scalar>
class Sac {
 public:
  using Mat = nn::Matrix<Scalar>;
  using Row = nn::RowVector<Scalar>;
  using Params = nn::ParamList<Scalar>;

  explicit Sac(const SacConfig& config);
  Sac(const Sac&) = delete;
  Sac& operator=(const Sac&) = delete;
  // noexcept: containers of Sac move it instead of copying (members are Eigen and std).
  Sac(Sac&&) noexcept = default;
  Sac& operator=(Sac&&) noexcept = default;

  // Actions in [-1, 1] (A x B) for inputs [s; z] ((O + D) x B): tanh(mean) when
  // deterministic, else a sample (rng is then used, A x B normal draws). The returned
  // buffer is valid until the next act().
  const Mat& act(const nn::ConstRef<Scalar>& obs_z, bool deterministic, std::mt19937_64& rng);

  // One SAC update (see the class comment).
  SacLosses update(const SacBatch<Scalar>& batch, std::mt19937_64& rng);

  // The update's loss terms with explicit noise and a given alpha, no optimiser step;
  // for gradient checks and diagnostics. With with_grad the policy (actorLoss) or
  // critic (criticLoss) gradients are left in their grad buffers, overwriting what was
  // there; actorLoss does not touch the critics' grads. eps, next_eps: A x B.
  Scalar actorLoss(const nn::ConstRef<Scalar>& obs, const nn::ConstRef<Scalar>& z,
                   const nn::ConstRef<Scalar>& eps, Scalar alpha, bool with_grad);
  // Returns {Q1 loss, Q2 loss}.
  std::pair<Scalar, Scalar> criticLoss(const SacBatch<Scalar>& batch,
                                       const nn::ConstRef<Scalar>& next_eps, Scalar alpha,
                                       bool with_grad);

  // Parameters (value and grad pointers into the networks; valid while this lives,
  // moves included) and optimiser state, for checkpoints.
  const Params& policyParams() const { return policy_params_; }
  const Params& q1Params() const { return q1_params_; }
  const Params& q2Params() const { return q2_params_; }
  const Params& targetQ1Params() const { return target_q1_params_; }
  const Params& targetQ2Params() const { return target_q2_params_; }
  const Params& logAlphaParams() const { return log_alpha_params_; }  // one 1 x 1 tensor
  // All of the above by name: policy, q1, q2, target_q1, target_q2, log_alpha.
  std::vector<std::pair<std::string, const Params*>> namedParams() const;

  nn::Adam<Scalar>& policyOptimizer() { return policy_adam_; }
  nn::Adam<Scalar>& q1Optimizer() { return q1_adam_; }
  nn::Adam<Scalar>& q2Optimizer() { return q2_adam_; }
  nn::Adam<Scalar>& alphaOptimizer() { return alpha_adam_; }
  const nn::Adam<Scalar>& policyOptimizer() const { return policy_adam_; }
  const nn::Adam<Scalar>& q1Optimizer() const { return q1_adam_; }
  const nn::Adam<Scalar>& q2Optimizer() const { return q2_adam_; }
  const nn::Adam<Scalar>& alphaOptimizer() const { return alpha_adam_; }
  // policy, q1, q2, alpha.
  std::vector<std::pair<std::string, nn::Adam<Scalar>*>> namedOptimizers();
  std::vector<std::pair<std::string, const nn::Adam<Scalar>*>> namedOptimizers() const;

  // update()'s threads (1 or 2; see SacConfig::threads), e.g. for a resumed run.
  void setThreads(int threads);
  int threads() const { return pair_->threads(); }

  Scalar logAlpha() const { return log_alpha_(0, 0); }
  void setLogAlpha(Scalar log_alpha) { log_alpha_(0, 0) = log_alpha; }
  Scalar alpha() const;
  Scalar targetEntropy() const { return target_entropy_; }
  // A scheduled target (config/step_schedule.h); throws std::invalid_argument if not finite.
  void setTargetEntropy(Scalar target);
  const SacConfig& config() const { return config_; }

  // The networks: policy [s, z] -> [mean; log_std] (2A), critics [s, z, a] -> 1.
  nn::Mlp<Scalar>& policy() { return policy_; }
  nn::Mlp<Scalar>& q1() { return q1_; }
  nn::Mlp<Scalar>& q2() { return q2_; }
  nn::Mlp<Scalar>& targetQ1() { return target_q1_; }
  nn::Mlp<Scalar>& targetQ2() { return target_q2_; }

 private:
  Sac(const SacConfig& config, std::mt19937_64&& init_rng);

  void requireBatch(const SacBatch<Scalar>& batch) const;
  void resizeBuffers(nn::Index batch_size);
  // Policy forward on [obs; z] with noise eps: fills a_new_ (in sza_new_) and log_pi_.
  void policyForward(const nn::ConstRef<Scalar>& obs, const nn::ConstRef<Scalar>& z,
                     const nn::ConstRef<Scalar>& eps);
  // Actor loss from the last policyForward; optional backward into the policy grads,
  // with beside() run next to that backward (it must not touch the policy's caches).
  template <typename Beside>
  Scalar actorFromForward(Scalar alpha, bool with_grad, Beside&& beside);
  // d(sum dq . Q)/da at the critic's last forward (A x B), in buffers (one per layer).
  const Mat& actionGradient(const nn::Mlp<Scalar>& critic, const Mat& dq,
                            std::vector<Mat>& buffers);
  // a' ~ pi(.|s', z') into next_sza_ and next_head_, in buffers of its own (not the
  // policy's caches, so that it can run beside the actor's backward).
  void nextAction(const SacBatch<Scalar>& batch, const nn::ConstRef<Scalar>& next_eps);
  // y_ from the target critics' last forward (on next_sza_) and next_head_'s log pi.
  void targetValue(const SacBatch<Scalar>& batch, Scalar alpha);
  // sza_ = [s; z; a] of the batch.
  void fillCriticInput(const SacBatch<Scalar>& batch);
  // Q_i(s, z, a) - y into dq; with_grad: its backward into the critic's grads.
  Scalar criticStep(nn::Mlp<Scalar>& critic, Mat& dq, bool with_grad);
  // The policy's forward at its current weights into buffers of the caller's.
  const Mat& forwardPolicy(const nn::ConstRef<Scalar>& in, std::vector<Mat>& hidden) const;

  SacConfig config_;
  nn::Index o_, d_, a_;  // obs, latent, action dims
  Scalar gamma_, tau_, target_entropy_;

  nn::Mlp<Scalar> policy_, q1_, q2_, target_q1_, target_q2_;
  nn::TanhGaussian<Scalar> head_;   // training head (update, loss functions)
  Mat log_alpha_, log_alpha_grad_;  // 1 x 1
  Params policy_params_, q1_params_, q2_params_, target_q1_params_, target_q2_params_,
      log_alpha_params_;
  nn::Adam<Scalar> policy_adam_, q1_adam_, q2_adam_, alpha_adam_;

  // update() buffers, sized for the current batch size.
  nn::Index batch_size_ = -1;
  Mat eps_, next_eps_;
  Mat sz_, next_sz_;              // [s; z], [s'; z']
  Mat sza_new_, sza_, next_sza_;  // [s; z; a~pi], [s; z; a_batch], [s'; z'; a'~pi]
  Row log_pi_;
  Mat q_min_, y_;  // 1 x B
  Mat dq1_, dq2_;  // 1 x B, actor loss w.r.t. each critic's output
  Mat d_action_;   // A x B
  std::vector<Mat> q1_action_grad_, q2_action_grad_;  // actionGradient's buffers
  Row d_log_prob_;                                    // 1 x B
  Mat d_policy_out_;                                  // 2A x B
  Mat dq_critic1_, dq_critic2_;                       // 1 x B, critic loss w.r.t. Q_i

  // nextAction()'s buffers: the target's own policy forward and head.
  std::vector<Mat> next_hidden_;
  nn::TanhGaussian<Scalar> next_head_;

  std::unique_ptr<nn::TaskPair> pair_;  // update()'s threads

  // act() buffers: its own forward (no cache shared with training) and head.
  std::vector<Mat> act_hidden_;
  Mat act_eps_;
  nn::TanhGaussian<Scalar> act_head_;
};

}  // namespace cemrl
