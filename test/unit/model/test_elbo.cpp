// The negative ELBO (paper eq. 10): value against a direct computation and gradients
// into encoder, decoder and learned prior against finite differences.
#include <gtest/gtest.h>

#include "cemrl/model/elbo.h"
#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/random.h"

namespace cemrl {
namespace {

using Mat = nn::Matrix<double>;
constexpr int kObs = 3, kAct = 2, kT = 3, kB = 4;

struct Problem {
  EncoderConfig ec;
  DecoderConfig dc;
  Mat contexts, mask, targets, eps;
};

Problem makeSetup(int K, int D, bool learned_prior, std::mt19937_64& rng) {
  Problem s;
  s.ec.input_dim = 2 * kObs + kAct + 1;
  s.ec.hidden = {6, 5};
  s.ec.num_classes = K;
  s.ec.latent_dim = D;
  s.ec.context_length = kT;
  s.ec.learned_prior = learned_prior;
  s.dc.obs_dim = kObs;
  s.dc.action_dim = kAct;
  s.dc.latent_dim = D;
  s.dc.state_dims = 2;
  s.dc.hidden = {5};
  s.contexts = Mat(s.ec.input_dim, kT * kB);
  nn::fillNormal(s.contexts, rng);
  s.mask = Mat::Ones(kT, kB);
  s.mask(0, 1) = 0;  // window 1 is at an episode start
  s.contexts.col(1 * kT).setZero();
  s.targets = Mat(s.ec.input_dim, kB);
  nn::fillNormal(s.targets, rng);
  s.eps = Mat(K * D, kB);
  nn::fillNormal(s.eps, rng);
  return s;
}

TEST(Elbo, ValueMatchesDirectComputation) {
  std::mt19937_64 rng(1);
  Problem s = makeSetup(2, 1, false, rng);
  GmmEncoder<double> enc(s.ec, rng);
  Decoder<double> dec(s.dc, rng);
  Elbo<double> elbo(0.1, 0.2);
  const ElboTerms terms = elbo.compute(enc, dec, s.contexts, s.mask, s.targets, s.eps, 1.5, 0.5, false);

  // By hand, one target and one class at a time.
  enc.forward(s.contexts, s.mask);
  double total = 0;
  for (int b = 0; b < kB; ++b) {
    double sum = 0, kl_y = std::log(2.0);
    for (int k = 0; k < 2; ++k) {
      const double q = enc.classProbs()(k, b), mu = enc.means()(k, b), var = enc.variances()(k, b);
      const double z = mu + std::sqrt(var) * s.eps(k, b);
      Mat st(kObs, 1), at(kAct, 1), zt(1, 1);
      st = s.targets.block(0, b, kObs, 1);
      at = s.targets.block(kObs, b, kAct, 1);
      zt(0, 0) = z;
      dec.forward(st, at, zt);
      const double ls = 0.5 * (dec.statePrediction() - s.targets.block(kObs + kAct + 1, b, 2, 1)).squaredNorm();
      const double lr = 0.5 * std::pow(dec.rewardPrediction()(0, 0) - s.targets(kObs + kAct, b), 2);
      const double p = k, ps = 0.5;
      const double kl = 0.5 * (var / (ps * ps) + (mu - p) * (mu - p) / (ps * ps) - 1 - std::log(var / (ps * ps)));
      sum += q * (1.5 * ls + 0.5 * lr + 0.1 * kl);
      kl_y += q * std::log(q);
    }
    total += sum + 0.2 * kl_y;
  }
  EXPECT_NEAR(terms.loss, total / kB, 1e-10);
}

// Class supervision: a labelled target's loss is its own class's terms plus
// label_weight * -log q(label); an unlabelled one (-1) keeps the plain ELBO.
TEST(Elbo, LabelledTargetsUseTheirClassAndCrossEntropy) {
  std::mt19937_64 rng(3);
  Problem s = makeSetup(3, 1, false, rng);
  GmmEncoder<double> enc(s.ec, rng);
  Decoder<double> dec(s.dc, rng);
  Elbo<double> elbo(0.1, 0.2, 0.7);  // beta_KL 0.2 for unlabelled targets, 0.7 on labels
  const std::vector<int> labels = {2, -1, 0, 1};
  const double plain = elbo.compute(enc, dec, s.contexts, s.mask, s.targets, s.eps, 1.5, 0.5, false).loss;
  const ElboTerms terms =
      elbo.compute(enc, dec, s.contexts, s.mask, s.targets, s.eps, 1.5, 0.5, false, &labels);

  enc.forward(s.contexts, s.mask);
  double total = 0, plain_total = 0;
  for (int b = 0; b < kB; ++b) {
    double per_class[3], kl_y = std::log(3.0);
    for (int k = 0; k < 3; ++k) {
      const double q = enc.classProbs()(k, b), mu = enc.means()(k, b), var = enc.variances()(k, b);
      Mat st = s.targets.block(0, b, kObs, 1), at = s.targets.block(kObs, b, kAct, 1), zt(1, 1);
      zt(0, 0) = mu + std::sqrt(var) * s.eps(k, b);
      dec.forward(st, at, zt);
      const double ls = 0.5 * (dec.statePrediction() - s.targets.block(kObs + kAct + 1, b, 2, 1)).squaredNorm();
      const double lr = 0.5 * std::pow(dec.rewardPrediction()(0, 0) - s.targets(kObs + kAct, b), 2);
      const double kl = 0.5 * (var / 0.25 + (mu - k) * (mu - k) / 0.25 - 1 - std::log(var / 0.25));
      per_class[k] = 1.5 * ls + 0.5 * lr + 0.1 * kl;
      kl_y += q * std::log(q);
    }
    double unsupervised = 0.2 * kl_y;
    for (int k = 0; k < 3; ++k) unsupervised += enc.classProbs()(k, b) * per_class[k];
    plain_total += unsupervised;
    const int l = labels[b];
    total += l < 0 ? unsupervised : per_class[l] - 0.7 * std::log(enc.classProbs()(l, b));
  }
  EXPECT_NEAR(plain, plain_total / kB, 1e-10);
  EXPECT_NEAR(terms.loss, total / kB, 1e-10);
  EXPECT_GT(std::abs(terms.loss - plain), 1e-3);  // the labels do change the loss
}

TEST(Elbo, LabelsOutsideTheClassesAreRejected) {
  std::mt19937_64 rng(3);
  Problem s = makeSetup(2, 1, false, rng);
  GmmEncoder<double> enc(s.ec, rng);
  Decoder<double> dec(s.dc, rng);
  Elbo<double> elbo(0.1, 0.2);
  for (const std::vector<int>& bad : {std::vector<int>{0, 1, 2, 0}, std::vector<int>{0, -2, 1, 0},
                                      std::vector<int>{0, 1}}) {
    EXPECT_THROW(elbo.compute(enc, dec, s.contexts, s.mask, s.targets, s.eps, 1, 1, false, &bad),
                 std::invalid_argument);
  }
}

void gradientCheck(int K, int D, bool learned_prior, const std::vector<int>* labels = nullptr) {
  std::mt19937_64 rng(7);
  Problem s = makeSetup(K, D, learned_prior, rng);
  GmmEncoder<double> enc(s.ec, rng);
  Decoder<double> dec(s.dc, rng);
  Elbo<double> elbo(0.3, 0.2, 0.9);
  auto loss = [&] {
    return elbo.compute(enc, dec, s.contexts, s.mask, s.targets, s.eps, 1.3, 0.7, false, labels)
        .loss;
  };
  nn::ParamList<double> params = enc.params();
  nn::appendParams(params, dec.params());
  if (learned_prior) {
    // Move the learned prior off its fixed-prior start so its gradient is generic.
    for (auto& p : enc.params()) {
      if (p.rows == 2 * D && p.cols == K) p.valueMap().array() += 0.3;
    }
  }
  nn::zeroGrads(params);
  elbo.compute(enc, dec, s.contexts, s.mask, s.targets, s.eps, 1.3, 0.7, true, labels);
  for (size_t i = 0; i < params.size(); ++i) {
    const Mat analytic = params[i].gradMap();
    Eigen::Map<Mat> value(params[i].value, params[i].rows, params[i].cols);
    const Mat numeric = nn::numericalGradient(loss, value);
    EXPECT_LT(nn::gradientError(analytic, numeric), 1e-6)
        << "K " << K << " D " << D << " parameter " << i << " of " << params.size();
  }
}

// Relative error bound 1e-6 on central differences in double (h = 1e-6).
TEST(Elbo, GradientCheckOneClass) { gradientCheck(1, 1, false); }
TEST(Elbo, GradientCheckTwoClassesTwoLatents) { gradientCheck(2, 2, false); }
TEST(Elbo, GradientCheckLearnedPrior) { gradientCheck(3, 1, true); }
TEST(Elbo, GradientCheckWithLabels) {
  const std::vector<int> labels = {2, -1, 0, 1};  // window 1 (an episode start) unlabelled
  gradientCheck(3, 1, false, &labels);
  gradientCheck(3, 2, true, &labels);
}

}  // namespace
}  // namespace cemrl
