// Tests of the SAC agent: gradients against finite differences, the loss terms against
// an independent recomputation, update() against its documented composition,
// determinism, targets, temperature, allocation-free hot paths and a small control task.
//
// This binary interposes malloc/calloc/realloc (as test/unit/nn/test_no_allocation.cpp
// does) to count heap allocations of update() and act().
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "cemrl/model/sac.h"
#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/polyak_update.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/tanh_gaussian.h"

#include "../allocation_counter.h"

using cemrl::Sac;
using cemrl::SacBatch;
using cemrl::SacConfig;
using cemrl::SacLosses;
using cemrl::nn::Index;
using cemrl::nn::Matrix;
using cemrl::nn::ParamList;

namespace {

template <typename Scalar>
Matrix<Scalar> randn(Index r, Index c, std::mt19937_64& rng, double scale = 1.0) {
  Matrix<Scalar> m(r, c);
  cemrl::nn::fillNormal(m, rng);
  m *= static_cast<Scalar>(scale);
  return m;
}

template <typename Scalar>
SacBatch<Scalar> randomBatch(const SacConfig& c, Index b, std::mt19937_64& rng) {
  SacBatch<Scalar> batch;
  batch.resize(c, b);
  cemrl::nn::fillNormal(batch.obs, rng);
  cemrl::nn::fillNormal(batch.z, rng);
  cemrl::nn::fillUniform(batch.action, rng, -1.0, 1.0);
  cemrl::nn::fillNormal(batch.reward, rng);
  cemrl::nn::fillNormal(batch.next_obs, rng);
  cemrl::nn::fillNormal(batch.next_z, rng);
  for (Index j = 0; j < b; ++j) batch.not_done(0, j) = (j % 3 == 2) ? Scalar(0) : Scalar(1);
  return batch;
}

SacConfig smallConfig(std::uint64_t seed) {
  SacConfig c;
  c.obs_dim = 3;
  c.latent_dim = 2;
  c.action_dim = 2;
  c.hidden_sizes = {16, 16};
  c.seed = seed;
  return c;
}

template <typename Scalar>
std::vector<Matrix<Scalar>> snapshot(const ParamList<Scalar>& params) {
  std::vector<Matrix<Scalar>> out;
  for (const auto& p : params) out.emplace_back(p.valueMap());
  return out;
}

template <typename Scalar>
bool bitIdentical(const ParamList<Scalar>& a, const ParamList<Scalar>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].rows != b[k].rows || a[k].cols != b[k].cols ||
        !std::equal(a[k].value, a[k].value + a[k].size(), b[k].value))
      return false;
  return true;
}

template <typename Scalar>
std::vector<Matrix<Scalar>> gradSnapshot(const ParamList<Scalar>& params) {
  std::vector<Matrix<Scalar>> out;
  for (const auto& p : params) out.emplace_back(p.gradMap());
  return out;
}

// Smallest |ReLU input| over the hidden layers' last forward: central differences
// must not straddle a ReLU kink.
template <typename Scalar>
double reluMargin(const cemrl::nn::Mlp<Scalar>& net) {
  double m = INFINITY;
  for (std::size_t i = 0; i + 1 < net.layers().size(); ++i)
    m = std::min(m, static_cast<double>(net.activationInput(i).cwiseAbs().minCoeff()));
  return m;
}

double gradNorm(const std::vector<Matrix<double>>& g) {
  double s = 0.0;
  for (const auto& m : g) s += m.squaredNorm();
  return std::sqrt(s);
}

}  // namespace

// ------------------------------------------------------------------ configuration

TEST(Sac, RejectsBadConfigAndBatchShapes) {
  SacConfig c = smallConfig(1);
  c.action_dim = 0;
  EXPECT_THROW(Sac<float>{c}, std::invalid_argument);
  c = smallConfig(1);
  c.tau = 1.5;
  EXPECT_THROW(Sac<float>{c}, std::invalid_argument);
  c = smallConfig(1);
  c.hidden_sizes = {16, 0};
  EXPECT_THROW(Sac<float>{c}, std::invalid_argument);

  Sac<float> agent(smallConfig(1));
  std::mt19937_64 rng(2);
  SacBatch<float> batch = randomBatch<float>(agent.config(), 8, rng);
  batch.z.resize(1, 8);  // latent_dim is 2
  EXPECT_THROW(agent.update(batch, rng), std::invalid_argument);
  batch = randomBatch<float>(agent.config(), 8, rng);
  batch.reward.resize(1, 7);
  EXPECT_THROW(agent.update(batch, rng), std::invalid_argument);
  EXPECT_THROW(agent.act(Matrix<float>::Zero(4, 1), true, rng), std::invalid_argument);
}

TEST(Sac, ConstructionDefaults) {
  SacConfig c = smallConfig(3);
  c.initial_log_alpha = 0.25;
  Sac<float> agent(c);
  EXPECT_FLOAT_EQ(agent.targetEntropy(), -2.0f);  // -|A|
  EXPECT_FLOAT_EQ(agent.logAlpha(), 0.25f);
  EXPECT_FLOAT_EQ(agent.alpha(), std::exp(0.25f));
  EXPECT_EQ(agent.policy().inFeatures(), 5);
  EXPECT_EQ(agent.policy().outFeatures(), 4);  // mean and log_std
  EXPECT_EQ(agent.q1().inFeatures(), 7);
  EXPECT_EQ(agent.q1().outFeatures(), 1);
  // Targets start as exact copies; the two critics are initialised differently.
  EXPECT_TRUE(bitIdentical(agent.targetQ1Params(), agent.q1Params()));
  EXPECT_TRUE(bitIdentical(agent.targetQ2Params(), agent.q2Params()));
  EXPECT_FALSE(bitIdentical(agent.q1Params(), agent.q2Params()));
  const auto named = agent.namedParams();
  ASSERT_EQ(named.size(), 6u);
  EXPECT_EQ(named[0].first, "policy");
  EXPECT_EQ(named[5].first, "log_alpha");
  EXPECT_EQ(named[5].second->front().valueMap()(0, 0), 0.25f);
  EXPECT_EQ(agent.namedOptimizers().size(), 4u);
  const Sac<float>& const_agent = agent;
  EXPECT_EQ(const_agent.namedOptimizers()[3].first, "alpha");
  EXPECT_EQ(const_agent.namedOptimizers()[3].second, &agent.alphaOptimizer());
  c.target_entropy = -0.5;
  EXPECT_FLOAT_EQ(Sac<float>(c).targetEntropy(), -0.5f);
}

// ------------------------------------------------------------------ gradients (double)
// Central differences, h = 1e-6, in double. Bound: max |analytic - numeric| /
// max(1, |numeric|) < 1e-6 over every entry of every tensor checked (nn's
// gradientError), with gradient norms of order 0.1-1, so a missing term fails.

namespace {
constexpr double kGradTol = 1e-6;

// Last layers larger than the 3e-3 init so that every path has a visible gradient.
void enlargeLastLayers(Sac<double>& agent, std::mt19937_64& rng) {
  agent.policy().layers().back().initWeightsUniform(rng, 0.3);
  agent.q1().layers().back().initWeightsUniform(rng, 0.5);
  agent.q2().layers().back().initWeightsUniform(rng, 0.5);
  agent.targetQ1().layers().back().initWeightsUniform(rng, 0.5);
  agent.targetQ2().layers().back().initWeightsUniform(rng, 0.5);
}
}  // namespace

TEST(SacGradient, ActorLossMatchesFiniteDifferences) {
  for (double alpha : {0.0, 0.7}) {  // 0: the critic path alone
    SCOPED_TRACE(alpha);
    Sac<double> agent(smallConfig(11));
    std::mt19937_64 rng(12);
    enlargeLastLayers(agent, rng);
    const Index b = 6;
    Matrix<double> obs = randn<double>(3, b, rng), z = randn<double>(2, b, rng);
    const Matrix<double> eps = randn<double>(2, b, rng);

    // Shift Q2 so that each critic is the minimum for half of the samples: both
    // backward paths are exercised.
    agent.actorLoss(obs, z, eps, alpha, false);
    std::vector<double> gaps(agent.q1().output().data(), agent.q1().output().data() + b);
    for (Index j = 0; j < b; ++j) gaps[j] -= agent.q2().output()(0, j);
    std::sort(gaps.begin(), gaps.end());
    agent.q2().layers().back().bias()(0) += 0.5 * (gaps[b / 2 - 1] + gaps[b / 2]);
    agent.actorLoss(obs, z, eps, alpha, false);
    ASSERT_GT(reluMargin(agent.policy()), 1e-4);
    ASSERT_GT(reluMargin(agent.q1()), 1e-4);
    ASSERT_GT(reluMargin(agent.q2()), 1e-4);
    // min(Q1, Q2) must not switch under the perturbation, and log_std stays unclamped.
    const Matrix<double> gap = agent.q1().output() - agent.q2().output();
    ASSERT_GT(gap.cwiseAbs().minCoeff(), 1e-4);
    ASSERT_LT(agent.policy().output().bottomRows(2).maxCoeff(), 1.9);
    ASSERT_TRUE((gap.array() < 0).any() && (gap.array() > 0).any());

    // Critic grads from a critic loss must survive the actor loss's backward.
    const SacBatch<double> batch = randomBatch<double>(agent.config(), b, rng);
    agent.criticLoss(batch, eps, 0.1, true);
    const auto q1_grads = gradSnapshot(agent.q1Params()), q2_grads = gradSnapshot(agent.q2Params());
    ASSERT_GT(gradNorm(q1_grads), 1e-3);

    agent.actorLoss(obs, z, eps, alpha, true);
    const auto& params = agent.policyParams();
    std::vector<Matrix<double>> analytic, numeric;
    for (const auto& p : params) analytic.emplace_back(p.gradMap());
    auto loss = [&] { return agent.actorLoss(obs, z, eps, alpha, false); };
    for (const auto& p : params)
      numeric.push_back(cemrl::nn::numericalGradient(loss, p.valueMap()));
    for (std::size_t k = 0; k < params.size(); ++k)
      EXPECT_LT(cemrl::nn::gradientError(analytic[k], numeric[k]), kGradTol) << "tensor " << k;
    EXPECT_GT(gradNorm(numeric), 1e-2);

    // The actor loss does not update the critics: their grads are untouched.
    EXPECT_TRUE(gradSnapshot(agent.q1Params()) == q1_grads);
    EXPECT_TRUE(gradSnapshot(agent.q2Params()) == q2_grads);
  }
}

TEST(SacGradient, CriticLossMatchesFiniteDifferences) {
  Sac<double> agent(smallConfig(13));
  std::mt19937_64 rng(14);
  enlargeLastLayers(agent, rng);
  const SacBatch<double> batch = randomBatch<double>(agent.config(), 6, rng);
  const Matrix<double> next_eps = randn<double>(2, 6, rng);
  const double alpha = 0.3;

  agent.criticLoss(batch, next_eps, alpha, true);
  agent.criticLoss(batch, next_eps, alpha, true);  // overwrites the grads, no accumulation
  ASSERT_GT(reluMargin(agent.q1()), 1e-4);
  ASSERT_GT(reluMargin(agent.q2()), 1e-4);
  auto loss = [&] {
    const auto [l1, l2] = agent.criticLoss(batch, next_eps, alpha, false);
    return l1 + l2;
  };
  for (const ParamList<double>* params : {&agent.q1Params(), &agent.q2Params()}) {
    std::vector<Matrix<double>> analytic, numeric;
    for (const auto& p : *params) analytic.emplace_back(p.gradMap());
    for (const auto& p : *params)
      numeric.push_back(cemrl::nn::numericalGradient(loss, p.valueMap()));
    for (std::size_t k = 0; k < params->size(); ++k)
      EXPECT_LT(cemrl::nn::gradientError(analytic[k], numeric[k]), kGradTol) << "tensor " << k;
    EXPECT_GT(gradNorm(numeric), 1e-2);
  }
}

// ------------------------------------------------------------------ loss values
// The formulas, recomputed from the public networks and nn::TanhGaussian.

TEST(SacLossValues, MatchIndependentRecomputation) {
  Sac<double> agent(smallConfig(15));
  std::mt19937_64 rng(16);
  enlargeLastLayers(agent, rng);
  const Index b = 7;
  const SacBatch<double> batch = randomBatch<double>(agent.config(), b, rng);
  const Matrix<double> eps = randn<double>(2, b, rng), next_eps = randn<double>(2, b, rng);
  const double alpha = 0.4, gamma = agent.config().gamma;

  auto stack = [](const Matrix<double>& a, const Matrix<double>& c) {
    Matrix<double> m(a.rows() + c.rows(), a.cols());
    m << a, c;
    return m;
  };
  cemrl::nn::TanhGaussian<double> head;

  // Actor: mean(alpha log pi - min(Q1, Q2)(s, z, a)), a = tanh(mean + sigma eps).
  const Matrix<double> sz = stack(batch.obs, batch.z);
  Matrix<double> out = agent.policy().forward(sz);
  const Matrix<double> a = head.forward(out.topRows(2), out.bottomRows(2), eps);
  const Matrix<double> log_pi = head.logProb();
  const Matrix<double> sza = stack(sz, a);
  const Matrix<double> qmin = agent.q1().forward(sza).cwiseMin(agent.q2().forward(sza));
  const double actor = (alpha * log_pi - qmin).mean();
  EXPECT_NEAR(agent.actorLoss(batch.obs, batch.z, eps, alpha, false), actor, 1e-12);

  // Critic: y = r + gamma not_done (min(Q1', Q2')(s', z', a') - alpha log pi(a'|s', z')).
  const Matrix<double> nsz = stack(batch.next_obs, batch.next_z);
  out = agent.policy().forward(nsz);
  const Matrix<double> na = head.forward(out.topRows(2), out.bottomRows(2), next_eps);
  const Matrix<double> next_log_pi = head.logProb();
  const Matrix<double> nsza = stack(nsz, na);
  const Matrix<double> tmin =
      agent.targetQ1().forward(nsza).cwiseMin(agent.targetQ2().forward(nsza));
  const Matrix<double> y =
      batch.reward.array() + gamma * batch.not_done.array() * (tmin - alpha * next_log_pi).array();
  const Matrix<double> sza_batch = stack(sz, batch.action);
  const double l1 = 0.5 * (agent.q1().forward(sza_batch) - y).squaredNorm() / b;
  const double l2 = 0.5 * (agent.q2().forward(sza_batch) - y).squaredNorm() / b;
  const auto [c1, c2] = agent.criticLoss(batch, next_eps, alpha, false);
  EXPECT_NEAR(c1, l1, 1e-12);
  EXPECT_NEAR(c2, l2, 1e-12);

  // done (not_done = 0): the target is the reward alone.
  SacBatch<double> terminal = batch;
  terminal.not_done.setZero();
  const auto [t1, t2] = agent.criticLoss(terminal, next_eps, alpha, false);
  EXPECT_NEAR(t1, 0.5 * (agent.q1().forward(sza_batch) - batch.reward).squaredNorm() / b, 1e-12);
  (void)t2;
}

// update() equals: alpha step, actor and critic gradients from the same snapshot,
// Adam steps, Polyak, with eps then eps' drawn from the rng. Bit for bit.
TEST(SacUpdate, EqualsItsDocumentedComposition) {
  Sac<double> a(smallConfig(17)), b(smallConfig(17));
  std::mt19937_64 data_rng(18);
  for (int step = 0; step < 3; ++step) {
    const SacBatch<double> batch = randomBatch<double>(a.config(), 5, data_rng);
    std::mt19937_64 rng_a(100 + step), rng_b(100 + step);
    const SacLosses losses = a.update(batch, rng_a);

    Matrix<double> eps(2, 5), next_eps(2, 5);
    cemrl::nn::fillNormal(eps, rng_b);
    cemrl::nn::fillNormal(next_eps, rng_b);
    // log pi of the policy sample, for the temperature step.
    Matrix<double> sz(5, 5);
    sz << batch.obs, batch.z;
    const Matrix<double> out = b.policy().forward(sz);
    cemrl::nn::TanhGaussian<double> head;
    head.forward(out.topRows(2), out.bottomRows(2), eps);
    const double log_pi_mean = head.logProb().mean();
    b.logAlphaParams().front().gradMap()(0, 0) = -(log_pi_mean + b.targetEntropy());
    b.alphaOptimizer().step();
    const double alpha = b.alpha();
    const double policy_loss = b.actorLoss(batch.obs, batch.z, eps, alpha, true);
    const auto [l1, l2] = b.criticLoss(batch, next_eps, alpha, true);
    b.policyOptimizer().step();
    b.q1Optimizer().step();
    b.q2Optimizer().step();
    cemrl::nn::polyakUpdate(b.targetQ1Params(), b.q1Params(), 5e-3);
    cemrl::nn::polyakUpdate(b.targetQ2Params(), b.q2Params(), 5e-3);

    EXPECT_EQ(losses.alpha, alpha);
    EXPECT_EQ(losses.alpha, a.alpha());  // the stepped temperature is the one used
    EXPECT_EQ(losses.policy_loss, policy_loss);
    EXPECT_EQ(losses.q1_loss, l1);
    EXPECT_EQ(losses.q2_loss, l2);
    EXPECT_DOUBLE_EQ(losses.log_pi_mean, log_pi_mean);
    const auto na = a.namedParams(), nb = b.namedParams();
    for (std::size_t k = 0; k < na.size(); ++k)
      EXPECT_TRUE(bitIdentical(*na[k].second, *nb[k].second)) << na[k].first << " step " << step;
  }
}

// ------------------------------------------------------------------ determinism

TEST(SacUpdate, SameSeedSameParametersDifferentSeedDifferent) {
  SacConfig c;
  c.obs_dim = 4;
  c.latent_dim = 1;
  c.action_dim = 2;
  c.hidden_sizes = {32, 32};
  auto run = [&](std::uint64_t seed) {
    c.seed = seed;
    auto agent = std::make_unique<Sac<float>>(c);
    std::mt19937_64 data_rng(5), update_rng(6);  // the same batches and noise for all
    for (int i = 0; i < 25; ++i) agent->update(randomBatch<float>(c, 16, data_rng), update_rng);
    return agent;
  };
  const auto a = run(3), b = run(3), other = run(4);
  const auto na = a->namedParams(), nb = b->namedParams(), no = other->namedParams();
  for (std::size_t k = 0; k < na.size(); ++k) {
    EXPECT_TRUE(bitIdentical(*na[k].second, *nb[k].second)) << na[k].first;
    // One scalar's Adam steps depend mostly on its gradient's sign: log_alpha may coincide.
    if (na[k].first != "log_alpha") {
      EXPECT_FALSE(bitIdentical(*na[k].second, *no[k].second)) << na[k].first;
    }
  }
  EXPECT_EQ(a->policyOptimizer().stepCount(), 25);
  for (std::size_t k = 0; k < a->q1Optimizer().secondMoments().size(); ++k)
    EXPECT_EQ(a->q1Optimizer().secondMoments()[k], b->q1Optimizer().secondMoments()[k]);
}

// threads = 2 splits the critics' work over two threads: the same bits as one thread, at
// a small shape and at the cheetah's (where gemm packs, in per-thread buffers).
TEST(SacUpdate, TwoThreadsGiveTheSameBitsAsOne) {
  struct Shape {
    SacConfig config;
    Index batch;
    int updates;
  };
  SacConfig small = smallConfig(31);
  SacConfig cheetah;
  cheetah.obs_dim = 20;
  cheetah.latent_dim = 1;
  cheetah.action_dim = 6;
  cheetah.seed = 32;
  for (const Shape& shape : {Shape{small, 16, 30}, Shape{cheetah, 256, 4}}) {
    auto run = [&](int threads, std::vector<SacLosses>& losses) {
      SacConfig c = shape.config;
      c.threads = threads;
      auto agent = std::make_unique<Sac<float>>(c);
      std::mt19937_64 data_rng(5), update_rng(6);
      for (int i = 0; i < shape.updates; ++i)
        losses.push_back(agent->update(randomBatch<float>(c, shape.batch, data_rng), update_rng));
      return agent;
    };
    std::vector<SacLosses> l1, l2;
    const auto one = run(1, l1), two = run(2, l2);
    const auto n1 = one->namedParams(), n2 = two->namedParams();
    for (std::size_t k = 0; k < n1.size(); ++k)
      EXPECT_TRUE(bitIdentical(*n1[k].second, *n2[k].second)) << n1[k].first;
    for (std::size_t i = 0; i < l1.size(); ++i) {
      EXPECT_EQ(l1[i].q1_loss, l2[i].q1_loss) << i;
      EXPECT_EQ(l1[i].q2_loss, l2[i].q2_loss) << i;
      EXPECT_EQ(l1[i].policy_loss, l2[i].policy_loss) << i;
      EXPECT_EQ(l1[i].q_target_mean, l2[i].q_target_mean) << i;
      EXPECT_EQ(l1[i].alpha, l2[i].alpha) << i;
    }
    EXPECT_EQ(one->q2Optimizer().secondMoments(), two->q2Optimizer().secondMoments());
  }
  SacConfig bad = smallConfig(1);
  bad.threads = 3;
  EXPECT_THROW(Sac<float>{bad}, std::invalid_argument);
}

// The optimisers and parameter lists point into the networks' heap buffers, which a
// move carries along: a moved agent trains exactly like one that never moved.
TEST(SacUpdate, MovedAgentTrainsLikeTheOriginal) {
  const SacConfig c = smallConfig(8);
  SacConfig other = smallConfig(9);
  other.hidden_sizes = {8};
  Sac<float> twin(c);
  Sac<float> source(c);
  Sac<float> moved(std::move(source));
  Sac<float> assigned(other);
  assigned = Sac<float>(c);
  std::mt19937_64 d1(1), d2(1), d3(1), r1(2), r2(2), r3(2);
  for (int i = 0; i < 5; ++i) {
    twin.update(randomBatch<float>(c, 8, d1), r1);
    moved.update(randomBatch<float>(c, 8, d2), r2);
    assigned.update(randomBatch<float>(c, 8, d3), r3);
  }
  const auto nt = twin.namedParams(), nm = moved.namedParams(), na = assigned.namedParams();
  for (std::size_t k = 0; k < nt.size(); ++k) {
    EXPECT_TRUE(bitIdentical(*nt[k].second, *nm[k].second)) << nt[k].first;
    EXPECT_TRUE(bitIdentical(*nt[k].second, *na[k].second)) << nt[k].first;
  }
  EXPECT_EQ(moved.policyOptimizer().stepCount(), 5);
}

// ------------------------------------------------------------------ targets

TEST(SacUpdate, TargetsMoveByTauTowardsTheCritics) {
  SacConfig c = smallConfig(19);
  c.tau = 0.02;
  Sac<double> agent(c);
  std::mt19937_64 rng(20);
  // A few updates first, so that targets and critics differ.
  for (int i = 0; i < 5; ++i) agent.update(randomBatch<double>(c, 8, rng), rng);
  const auto t1_old = snapshot(agent.targetQ1Params());
  const auto t2_old = snapshot(agent.targetQ2Params());
  const auto q1_old = snapshot(agent.q1Params());
  agent.update(randomBatch<double>(c, 8, rng), rng);
  const auto t1 = snapshot(agent.targetQ1Params()), q1 = snapshot(agent.q1Params());
  const auto t2 = snapshot(agent.targetQ2Params()), q2 = snapshot(agent.q2Params());
  ASSERT_EQ(t1.size(), 6u);
  for (std::size_t k = 0; k < t1.size(); ++k) {
    // Towards the stepped critics: t = tau q_new + (1 - tau) t_old.
    const Matrix<double> e1 = 0.02 * q1[k] + 0.98 * t1_old[k];
    const Matrix<double> e2 = 0.02 * q2[k] + 0.98 * t2_old[k];
    EXPECT_LT((t1[k] - e1).cwiseAbs().maxCoeff(), 1e-14) << k;  // rounding only
    EXPECT_LT((t2[k] - e2).cwiseAbs().maxCoeff(), 1e-14) << k;
    // Not towards the critics before their step, and really moved.
    EXPECT_GT((t1[k] - (0.02 * q1_old[k] + 0.98 * t1_old[k])).cwiseAbs().maxCoeff(), 1e-9) << k;
    EXPECT_GT((t1[k] - t1_old[k]).cwiseAbs().maxCoeff(), 1e-7) << k;
  }
}

// ------------------------------------------------------------------ temperature

TEST(SacUpdate, AlphaFallsAboveTargetEntropyAndRisesBelow) {
  SacConfig c = smallConfig(21);
  c.action_dim = 3;  // target entropy -3
  for (const double log_std : {0.5, -4.0}) {
    SCOPED_TRACE(log_std);
    Sac<double> agent(c);
    // Construct the entropy: the log_std half of the output is the constant log_std.
    auto& last = agent.policy().layers().back();
    last.weight().bottomRows(3).setZero();
    last.bias().tail(3).setConstant(log_std);
    std::mt19937_64 rng(22);
    const SacLosses first = agent.update(randomBatch<double>(c, 64, rng), rng);
    // Entropy estimate -mean(log pi) per dimension: about 0.5 (wide) and -2.6 (narrow).
    const bool above = -first.log_pi_mean > agent.targetEntropy();
    ASSERT_EQ(above, log_std > 0) << "log pi mean " << first.log_pi_mean;
    // Adam's first step has size lr in the direction of -sign(gradient).
    EXPECT_NEAR(agent.logAlpha(), above ? -3e-4 : 3e-4, 1e-6);
    EXPECT_DOUBLE_EQ(first.alpha, std::exp(agent.logAlpha()));
    double prev = agent.logAlpha();
    for (int i = 0; i < 20; ++i) {
      agent.update(randomBatch<double>(c, 64, rng), rng);
      if (above) {
        EXPECT_LT(agent.logAlpha(), prev);
      } else {
        EXPECT_GT(agent.logAlpha(), prev);
      }
      prev = agent.logAlpha();
    }
  }
}

// ------------------------------------------------------------------ act

TEST(SacAct, DeterministicIsTanhOfPolicyMeanAndSamplesAreBounded) {
  SacConfig c = smallConfig(23);
  Sac<float> agent(c);
  std::mt19937_64 rng(24);
  agent.policy().layers().back().initWeightsUniform(rng, 1.0f);  // means well past +-1
  for (Index b : {1, 9}) {
    const Matrix<float> x = randn<float>(5, b, rng, 2.0);
    const Matrix<float> expected = agent.policy().forward(x).topRows(2).array().tanh();
    const Matrix<float> det = agent.act(x, true, rng);
    ASSERT_EQ(det.rows(), 2);
    ASSERT_EQ(det.cols(), b);
    EXPECT_LT((det - expected).cwiseAbs().maxCoeff(), 1e-5f);
    std::mt19937_64 r1(7), r2(7);
    const Matrix<float> s1 = agent.act(x, false, r1);
    const Matrix<float> s2 = agent.act(x, false, r2);
    EXPECT_EQ(s1, s2);
    EXPECT_GT((s1 - det).cwiseAbs().maxCoeff(), 1e-3f);
    EXPECT_LE(s1.cwiseAbs().maxCoeff(), 1.0f);
  }
}

// ------------------------------------------------------------------ no allocation

TEST(SacNoAllocation, UpdateAndActAtConstantBatchSize) {
  for (int threads : {1, 2}) {
  SCOPED_TRACE(threads);
  // The CEMRL cheetah shape: obs 20, z 1, action 6, 3 x 300, batch 256, float.
  SacConfig c;
  c.obs_dim = 20;
  c.latent_dim = 1;
  c.action_dim = 6;
  c.threads = threads;
  Sac<float> agent(c);
  std::mt19937_64 rng(25);
  const SacBatch<float> batch = randomBatch<float>(c, 256, rng);
  const Matrix<float> x1 = randn<float>(21, 1, rng);
  SacLosses losses;
  auto step = [&] {
    losses = agent.update(batch, rng);
    agent.act(x1, false, rng);  // acting at B = 1 between updates at B = 256
    agent.act(x1, true, rng);
  };
  step();
  const long before = g_allocations.load();
  for (int i = 0; i < 3; ++i) step();
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(losses.q1_loss) && std::isfinite(losses.policy_loss));
  // The counter itself works.
  const long mark = g_allocations.load();
  {
    Matrix<float> m(50, 50);
    m.setZero();
  }
  EXPECT_GT(g_allocations.load() - mark, 0);
  }
}

// ------------------------------------------------------------------ learning

namespace {

// 1-D point mass: x' = x + 0.2 a, reward -|x' - goal|; z = goal. x0, goal ~ U[-1, 1],
// 15 steps (episodes end by the time limit only: not_done = 1 throughout).
constexpr int kEpisodeSteps = 15;
constexpr float kStepSize = 0.2f;

struct PointMassResult {
  double trained = 0.0;  // mean final |x - goal|, deterministic policy
  double random = 0.0;   // the same start states and goals, uniform random actions
  double seconds = 0.0;
};

// Batched evaluation of E episodes; policy maps [x; goal] (2 x E) to actions (1 x E).
template <typename Policy>
double meanFinalDistance(Policy&& policy, std::uint64_t seed, Index episodes) {
  std::mt19937_64 rng(seed);
  Matrix<float> x(1, episodes), goal(1, episodes), input(2, episodes);
  cemrl::nn::fillUniform(x, rng, -1.0, 1.0);
  cemrl::nn::fillUniform(goal, rng, -1.0, 1.0);
  for (int t = 0; t < kEpisodeSteps; ++t) {
    input << x, goal;
    x += kStepSize * policy(input, rng);
  }
  return (x - goal).cwiseAbs().mean();
}

PointMassResult trainPointMass(std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  SacConfig c;
  c.obs_dim = 1;
  c.latent_dim = 1;
  c.action_dim = 1;
  c.hidden_sizes = {64, 64};
  c.gamma = 0.9;  // 15-step episodes: a short horizon suffices and learns faster
  c.policy_lr = c.q_lr = c.alpha_lr = 1e-3;
  c.seed = seed;
  Sac<float> agent(c);
  std::mt19937_64 rng(seed * 1000 + 1);

  const int warmup = 500, updates = 2500, total = warmup + updates;
  const Index batch_size = 128;
  std::vector<float> obs, goal, action, reward, next_obs;
  SacBatch<float> batch;
  batch.resize(c, batch_size);
  batch.not_done.setOnes();  // only time-limit ends

  Matrix<float> input(2, 1);
  float x = 0.f, g = 0.f;
  int t = kEpisodeSteps;
  for (int step = 0; step < total; ++step) {
    if (t == kEpisodeSteps) {
      x = static_cast<float>(cemrl::nn::uniform(rng, -1.0, 1.0));
      g = static_cast<float>(cemrl::nn::uniform(rng, -1.0, 1.0));
      t = 0;
    }
    input << x, g;
    const float a = step < warmup ? static_cast<float>(cemrl::nn::uniform(rng, -1.0, 1.0))
                                  : agent.act(input, false, rng)(0, 0);
    const float nx = x + kStepSize * a;
    obs.push_back(x);
    goal.push_back(g);
    action.push_back(a);
    reward.push_back(-std::abs(nx - g));
    next_obs.push_back(nx);
    x = nx;
    ++t;
    if (step < warmup) continue;
    for (Index j = 0; j < batch_size; ++j) {
      const std::size_t i = rng() % obs.size();  // std distributions differ across libraries
      batch.obs(0, j) = obs[i];
      batch.z(0, j) = goal[i];
      batch.action(0, j) = action[i];
      batch.reward(0, j) = reward[i];
      batch.next_obs(0, j) = next_obs[i];
      batch.next_z(0, j) = goal[i];
    }
    agent.update(batch, rng);
  }

  PointMassResult r;
  const Index episodes = 200;
  r.trained = meanFinalDistance(
      [&](const Matrix<float>& in, std::mt19937_64& er) -> Matrix<float> {
        return agent.act(in, true, er);
      },
      seed + 77, episodes);
  r.random = meanFinalDistance(
      [&](const Matrix<float>& in, std::mt19937_64& er) -> Matrix<float> {
        Matrix<float> a(1, in.cols());
        cemrl::nn::fillUniform(a, er, -1.0, 1.0);
        return a;
      },
      seed + 77, episodes);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace

// Thresholds: the trained deterministic policy ends within 0.05 of the goal on average
// and at most a quarter of the random policy's distance (about 0.7; the task allows 0).
TEST(SacLearning, PointMassReachesGoalGivenAsZ) {
  const PointMassResult r = trainPointMass(1);
  std::printf("point mass: trained %.4f, random %.4f, %.1f s\n", r.trained, r.random, r.seconds);
  EXPECT_LT(r.trained, 0.05);
  EXPECT_LT(r.trained, 0.25 * r.random);
}
