#include "cemrl/model/sac.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cemrl/nn/gemm.h"
#include "cemrl/nn/polyak_update.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/shape_check.h"

namespace cemrl {

namespace {

using nn::Index;

SacConfig validated(const SacConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("SacConfig: " + what); };
  if (c.obs_dim <= 0) fail("obs_dim must be positive");
  if (c.latent_dim < 0) fail("latent_dim must not be negative");
  if (c.action_dim <= 0) fail("action_dim must be positive");
  for (Index h : c.hidden_sizes)
    if (h <= 0) fail("hidden sizes must be positive");
  if (!(c.policy_lr > 0.0 && c.q_lr > 0.0 && c.alpha_lr > 0.0))
    fail("learning rates must be positive");
  if (!(c.gamma >= 0.0 && c.gamma <= 1.0)) fail("gamma must lie in [0, 1]");
  if (!(c.tau >= 0.0 && c.tau <= 1.0)) fail("tau must lie in [0, 1]");
  if (c.target_entropy && !std::isfinite(*c.target_entropy)) fail("target_entropy must be finite");
  if (!std::isfinite(c.initial_log_alpha)) fail("initial_log_alpha must be finite");
  if (c.threads != 1 && c.threads != 2) fail("threads must be 1 or 2");
  return c;
}

std::vector<Index> widths(Index in, const std::vector<Index>& hidden, Index out) {
  std::vector<Index> w;
  w.reserve(hidden.size() + 2);
  w.push_back(in);
  w.insert(w.end(), hidden.begin(), hidden.end());
  w.push_back(out);
  return w;
}

}  // namespace

template <typename Scalar>
void SacBatch<Scalar>::resize(const SacConfig& config, nn::Index batch_size) {
  obs.resize(config.obs_dim, batch_size);
  z.resize(config.latent_dim, batch_size);
  action.resize(config.action_dim, batch_size);
  reward.resize(1, batch_size);
  next_obs.resize(config.obs_dim, batch_size);
  next_z.resize(config.latent_dim, batch_size);
  not_done.resize(1, batch_size);
}

template <typename Scalar>
Sac<Scalar>::Sac(const SacConfig& config) : Sac(validated(config), std::mt19937_64(config.seed)) {}

template <typename Scalar>
Sac<Scalar>::Sac(const SacConfig& config, std::mt19937_64&& init_rng)
    : config_(config),
      o_(config.obs_dim),
      d_(config.latent_dim),
      a_(config.action_dim),
      gamma_(static_cast<Scalar>(config.gamma)),
      tau_(static_cast<Scalar>(config.tau)),
      target_entropy_(static_cast<Scalar>(config.initialTargetEntropy())),
      // Initialisation order fixes the rng stream: policy, Q1, Q2.
      policy_(widths(o_ + d_, config.hidden_sizes, 2 * a_), init_rng),
      q1_(widths(o_ + d_ + a_, config.hidden_sizes, 1), init_rng),
      q2_(widths(o_ + d_ + a_, config.hidden_sizes, 1), init_rng),
      target_q1_(q1_),
      target_q2_(q2_),
      log_alpha_(Mat::Constant(1, 1, static_cast<Scalar>(config.initial_log_alpha))),
      log_alpha_grad_(Mat::Zero(1, 1)),
      policy_params_(policy_.params()),
      q1_params_(q1_.params()),
      q2_params_(q2_.params()),
      target_q1_params_(target_q1_.params()),
      target_q2_params_(target_q2_.params()),
      log_alpha_params_{nn::Param<Scalar>{log_alpha_.data(), log_alpha_grad_.data(), 1, 1}},
      policy_adam_(policy_params_, config.policy_lr),
      q1_adam_(q1_params_, config.q_lr),
      q2_adam_(q2_params_, config.q_lr),
      alpha_adam_(log_alpha_params_, config.alpha_lr),
      next_hidden_(policy_.layers().size()),
      pair_(std::make_unique<nn::TaskPair>(config.threads)),
      act_hidden_(policy_.layers().size()) {}

template <typename Scalar>
void Sac<Scalar>::setThreads(int threads) {
  pair_->reset(threads);  // throws unless 1 or 2
  config_.threads = threads;
}

template <typename Scalar>
void Sac<Scalar>::setTargetEntropy(Scalar target) {
  if (!std::isfinite(target)) {
    throw std::invalid_argument("Sac: target_entropy must be finite");
  }
  target_entropy_ = target;
}

template <typename Scalar>
Scalar Sac<Scalar>::alpha() const {
  return std::exp(log_alpha_(0, 0));
}

template <typename Scalar>
std::vector<std::pair<std::string, const typename Sac<Scalar>::Params*>> Sac<Scalar>::namedParams()
    const {
  return {{"policy", &policy_params_},
          {"q1", &q1_params_},
          {"q2", &q2_params_},
          {"target_q1", &target_q1_params_},
          {"target_q2", &target_q2_params_},
          {"log_alpha", &log_alpha_params_}};
}

template <typename Scalar>
std::vector<std::pair<std::string, nn::Adam<Scalar>*>> Sac<Scalar>::namedOptimizers() {
  return {{"policy", &policy_adam_}, {"q1", &q1_adam_}, {"q2", &q2_adam_}, {"alpha", &alpha_adam_}};
}

template <typename Scalar>
std::vector<std::pair<std::string, const nn::Adam<Scalar>*>> Sac<Scalar>::namedOptimizers() const {
  return {{"policy", &policy_adam_}, {"q1", &q1_adam_}, {"q2", &q2_adam_}, {"alpha", &alpha_adam_}};
}

template <typename Scalar>
const typename Sac<Scalar>::Mat& Sac<Scalar>::act(const nn::ConstRef<Scalar>& obs_z,
                                                  bool deterministic, std::mt19937_64& rng) {
  nn::requireShape("Sac::act", "input [s; z]", obs_z.rows(), obs_z.cols(), o_ + d_, -1);
  const Index b = obs_z.cols();
  forwardPolicy(obs_z, act_hidden_);
  const Mat& out = act_hidden_.back();
  if (deterministic) return act_head_.deterministic(out.topRows(a_));
  act_eps_.resize(a_, b);
  nn::fillNormal(act_eps_, rng);
  return act_head_.forward(out.topRows(a_), out.bottomRows(a_), act_eps_);
}

template <typename Scalar>
const typename Sac<Scalar>::Mat& Sac<Scalar>::forwardPolicy(const nn::ConstRef<Scalar>& in,
                                                            std::vector<Mat>& hidden) const {
  // Mlp::forward's arithmetic (the same bits), without its caches.
  const auto& layers = policy_.layers();
  const Index b = in.cols();
  for (std::size_t i = 0; i < layers.size(); ++i) {
    Mat& h = hidden[i];
    h.resize(layers[i].outFeatures(), b);
    if (i == 0)
      nn::gemm<Scalar>(h, layers[i].weight(), false, in, false, false);
    else
      nn::gemm<Scalar>(h, layers[i].weight(), false, hidden[i - 1], false, false);
    h.colwise() += layers[i].bias();
    if (i + 1 < layers.size()) h = h.cwiseMax(Scalar(0));
  }
  return hidden.back();
}

template <typename Scalar>
void Sac<Scalar>::requireBatch(const SacBatch<Scalar>& batch) const {
  const Index b = batch.obs.cols();
  if (b <= 0) throw std::invalid_argument("Sac: empty batch");
  nn::requireShape("Sac", "batch obs", batch.obs.rows(), b, o_, b);
  nn::requireShape("Sac", "batch z", batch.z.rows(), batch.z.cols(), d_, b);
  nn::requireShape("Sac", "batch action", batch.action.rows(), batch.action.cols(), a_, b);
  nn::requireShape("Sac", "batch reward", batch.reward.rows(), batch.reward.cols(), 1, b);
  nn::requireShape("Sac", "batch next_obs", batch.next_obs.rows(), batch.next_obs.cols(), o_, b);
  nn::requireShape("Sac", "batch next_z", batch.next_z.rows(), batch.next_z.cols(), d_, b);
  nn::requireShape("Sac", "batch not_done", batch.not_done.rows(), batch.not_done.cols(), 1, b);
}

template <typename Scalar>
void Sac<Scalar>::resizeBuffers(Index b) {
  if (b == batch_size_) return;
  batch_size_ = b;
  eps_.resize(a_, b);
  next_eps_.resize(a_, b);
  sz_.resize(o_ + d_, b);
  next_sz_.resize(o_ + d_, b);
  sza_new_.resize(o_ + d_ + a_, b);
  sza_.resize(o_ + d_ + a_, b);
  next_sza_.resize(o_ + d_ + a_, b);
  log_pi_.resize(b);
  q_min_.resize(1, b);
  y_.resize(1, b);
  dq1_.resize(1, b);
  dq2_.resize(1, b);
  d_action_.resize(a_, b);
  d_log_prob_.resize(b);
  d_policy_out_.resize(2 * a_, b);
  dq_critic1_.resize(1, b);
  dq_critic2_.resize(1, b);
}

template <typename Scalar>
void Sac<Scalar>::policyForward(const nn::ConstRef<Scalar>& obs, const nn::ConstRef<Scalar>& z,
                                const nn::ConstRef<Scalar>& eps) {
  sz_.topRows(o_) = obs;
  sz_.bottomRows(d_) = z;
  const Mat& out = policy_.forward(sz_);
  head_.forward(out.topRows(a_), out.bottomRows(a_), eps);
  log_pi_ = head_.logProb();
  sza_new_.topRows(o_ + d_) = sz_;
  sza_new_.bottomRows(a_) = head_.action();
}

template <typename Scalar>
template <typename Beside>
Scalar Sac<Scalar>::actorFromForward(Scalar alpha, bool with_grad, Beside&& beside) {
  const Scalar b = static_cast<Scalar>(sza_new_.cols());
  pair_->run([&] { q1_.forward(sza_new_); }, [&] { q2_.forward(sza_new_); });
  const Mat& q1 = q1_.output();
  const Mat& q2 = q2_.output();
  q_min_ = q1.cwiseMin(q2);
  const Scalar loss = (alpha * log_pi_.sum() - q_min_.sum()) / b;
  if (!with_grad) {
    beside();
    return loss;
  }

  // d loss / d min(Q1, Q2) = -1/B goes to the smaller critic (Q1 on ties).
  dq1_ = (q1.array() <= q2.array()).template cast<Scalar>() * (Scalar(-1) / b);
  dq2_ = (q1.array() > q2.array()).template cast<Scalar>() * (Scalar(-1) / b);
  pair_->run([&] { actionGradient(q1_, dq1_, q1_action_grad_); },
             [&] { actionGradient(q2_, dq2_, q2_action_grad_); });
  d_action_ = q1_action_grad_[0] + q2_action_grad_[0];
  d_log_prob_.setConstant(alpha / b);
  head_.backward(d_action_, d_log_prob_);
  d_policy_out_.topRows(a_) = head_.meanGrad();
  d_policy_out_.bottomRows(a_) = head_.logStdGrad();
  pair_->run(
      [&] {
        policy_.zeroGrad();
        policy_.backward(d_policy_out_, false);
      },
      beside);
  return loss;
}

template <typename Scalar>
const typename Sac<Scalar>::Mat& Sac<Scalar>::actionGradient(const nn::Mlp<Scalar>& critic,
                                                             const Mat& dq,
                                                             std::vector<Mat>& buffers) {
  // Mlp::backward's input-gradient chain without its weight-gradient products (about
  // 11 % of an update at 3 x 300) and without touching the critic's grad buffers:
  // dx_i = W_i^T g, then the ReLU mask of the layer below (its input > 0, as nn::ReLU
  // takes the derivative at 0 as 0). Layer 0 only for the action columns.
  const auto& layers = critic.layers();
  const std::size_t n = layers.size();
  buffers.resize(n);
  const Mat* g = &dq;
  for (std::size_t i = n; i-- > 0;) {
    Mat& dx = buffers[i];
    if (i > 0) {
      dx.resize(layers[i].inFeatures(), dq.cols());
      nn::gemm<Scalar>(dx, layers[i].weight(), true, *g, false, false);
      dx = (critic.activationInput(i - 1).array() > Scalar(0)).select(dx.array(), Scalar(0));
    } else {
      dx.resize(a_, dq.cols());
      nn::gemm<Scalar>(dx, layers[0].weight().rightCols(a_), true, *g, false, false);
    }
    g = &dx;
  }
  return buffers[0];
}

template <typename Scalar>
void Sac<Scalar>::nextAction(const SacBatch<Scalar>& batch, const nn::ConstRef<Scalar>& next_eps) {
  next_sz_.topRows(o_) = batch.next_obs;
  next_sz_.bottomRows(d_) = batch.next_z;
  const Mat& out = forwardPolicy(next_sz_, next_hidden_);
  const Mat& next_action = next_head_.forward(out.topRows(a_), out.bottomRows(a_), next_eps);
  next_sza_.topRows(o_ + d_) = next_sz_;
  next_sza_.bottomRows(a_) = next_action;
}

template <typename Scalar>
void Sac<Scalar>::targetValue(const SacBatch<Scalar>& batch, Scalar alpha) {
  y_.array() = batch.reward.array() +
               gamma_ * batch.not_done.array() *
                   (target_q1_.output().array().min(target_q2_.output().array()) -
                    alpha * next_head_.logProb().array());
}

template <typename Scalar>
void Sac<Scalar>::fillCriticInput(const SacBatch<Scalar>& batch) {
  sza_.topRows(o_) = batch.obs;
  sza_.middleRows(o_, d_) = batch.z;
  sza_.bottomRows(a_) = batch.action;
}

template <typename Scalar>
Scalar Sac<Scalar>::criticStep(nn::Mlp<Scalar>& critic, Mat& dq, bool with_grad) {
  // 0.5 * mean((Q - y)^2); gradient (Q - y) / B.
  const Scalar inv_b = Scalar(1) / static_cast<Scalar>(sza_.cols());
  dq = critic.forward(sza_) - y_;
  const Scalar loss = Scalar(0.5) * dq.squaredNorm() * inv_b;
  if (with_grad) {
    dq *= inv_b;
    critic.zeroGrad();
    critic.backward(dq, false);
  }
  return loss;
}

template <typename Scalar>
Scalar Sac<Scalar>::actorLoss(const nn::ConstRef<Scalar>& obs, const nn::ConstRef<Scalar>& z,
                              const nn::ConstRef<Scalar>& eps, Scalar alpha, bool with_grad) {
  const Index b = obs.cols();
  if (b <= 0) throw std::invalid_argument("Sac::actorLoss: empty batch");
  nn::requireShape("Sac::actorLoss", "obs", obs.rows(), b, o_, b);
  nn::requireShape("Sac::actorLoss", "z", z.rows(), z.cols(), d_, b);
  nn::requireShape("Sac::actorLoss", "eps", eps.rows(), eps.cols(), a_, b);
  resizeBuffers(b);
  policyForward(obs, z, eps);
  return actorFromForward(alpha, with_grad, [] {});
}

template <typename Scalar>
std::pair<Scalar, Scalar> Sac<Scalar>::criticLoss(const SacBatch<Scalar>& batch,
                                                  const nn::ConstRef<Scalar>& next_eps,
                                                  Scalar alpha, bool with_grad) {
  requireBatch(batch);
  const Index b = batch.size();
  nn::requireShape("Sac::criticLoss", "next_eps", next_eps.rows(), next_eps.cols(), a_, b);
  resizeBuffers(b);
  nextAction(batch, next_eps);
  pair_->run([&] { target_q1_.forward(next_sza_); }, [&] { target_q2_.forward(next_sza_); });
  targetValue(batch, alpha);
  fillCriticInput(batch);
  Scalar loss1 = 0, loss2 = 0;
  pair_->run([&] { loss1 = criticStep(q1_, dq_critic1_, with_grad); },
             [&] { loss2 = criticStep(q2_, dq_critic2_, with_grad); });
  return {loss1, loss2};
}

template <typename Scalar>
SacLosses Sac<Scalar>::update(const SacBatch<Scalar>& batch, std::mt19937_64& rng) {
  requireBatch(batch);
  const Index b = batch.size();
  resizeBuffers(b);
  nn::fillNormal(eps_, rng);
  nn::fillNormal(next_eps_, rng);
  SacLosses out;

  // Two threads: a', the target critics and each critic's own work go beside the
  // policy's; every gradient is computed before any parameter it depends on moves.
  // 1-2. Sample from the policy, then the temperature step (log pi is a constant there);
  // beside them a' ~ pi(.|s', z') for 4 (its own buffers).
  pair_->run(
      [&] {
        policyForward(batch.obs, batch.z, eps_);
        const Scalar entropy_gap = log_pi_.mean() + target_entropy_;
        out.alpha_loss =
            -static_cast<double>(log_alpha_(0, 0)) * static_cast<double>(entropy_gap);
        log_alpha_grad_(0, 0) = -entropy_gap;
        alpha_adam_.step();
      },
      [&] { nextAction(batch, next_eps_); });
  const Scalar alpha = std::exp(log_alpha_(0, 0));
  out.alpha = static_cast<double>(alpha);
  out.log_pi_mean = static_cast<double>(log_pi_.mean());

  // 3. Actor gradient (policy grads), the target critics beside its backward; 4. the
  // critic target, then per critic its gradient, 5. its step and 6. its target's Polyak
  // step, the policy's step with the first.
  out.policy_loss = static_cast<double>(actorFromForward(alpha, true, [&] {
    target_q1_.forward(next_sza_);
    target_q2_.forward(next_sza_);
  }));
  targetValue(batch, alpha);
  fillCriticInput(batch);
  Scalar l1 = 0, l2 = 0;
  pair_->run(
      [&] {
        policy_adam_.step();
        l1 = criticStep(q1_, dq_critic1_, true);
        q1_adam_.step();
        nn::polyakUpdate(target_q1_params_, q1_params_, tau_);
      },
      [&] {
        l2 = criticStep(q2_, dq_critic2_, true);
        q2_adam_.step();
        nn::polyakUpdate(target_q2_params_, q2_params_, tau_);
      });
  out.q1_loss = static_cast<double>(l1);
  out.q2_loss = static_cast<double>(l2);
  out.q1_mean = static_cast<double>(q1_.output().mean());  // the forward before the step
  out.q2_mean = static_cast<double>(q2_.output().mean());
  out.q_target_mean = static_cast<double>(y_.mean());
  return out;
}

template struct SacBatch<float>;
template struct SacBatch<double>;
template class Sac<float>;
template class Sac<double>;

}  // namespace cemrl
