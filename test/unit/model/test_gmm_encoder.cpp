// GMM encoder: fusion with masks (closed form, permutation invariance, one transition
// gives its own factor, empty window gives the prior) and gradient checks.
#include <gtest/gtest.h>

#include "cemrl/model/gmm_encoder.h"
#include "cemrl/nn/gradient_check.h"
#include "cemrl/nn/random.h"

namespace cemrl {
namespace {

using Mat = nn::Matrix<double>;

EncoderConfig smallConfig(bool learned_prior = false) {
  EncoderConfig c;
  c.input_dim = 5;
  c.hidden = {8, 7};
  c.num_classes = 3;
  c.latent_dim = 2;
  c.context_length = 4;
  c.learned_prior = learned_prior;
  return c;
}

struct Windows {
  Mat contexts, mask;
};

Windows randomWindows(int B, std::mt19937_64& rng) {
  const EncoderConfig c = smallConfig();
  Windows w{Mat(c.input_dim, c.context_length * B), Mat::Ones(c.context_length, B)};
  nn::fillNormal(w.contexts, rng);
  // Window 1 starts an episode: only its last two entries are real.
  if (B > 1) {
    w.mask(0, 1) = w.mask(1, 1) = 0;
    w.contexts.col(1 * c.context_length).setZero();
    w.contexts.col(1 * c.context_length + 1).setZero();
  }
  return w;
}

TEST(GmmEncoder, FusionMatchesClosedFormWithPadding) {
  std::mt19937_64 rng(1);
  GmmEncoder<double> enc(smallConfig(), rng);
  Windows w = randomWindows(3, rng);
  enc.forward(w.contexts, w.mask);
  // Per-transition factors from single-entry windows.
  const int T = 4, KD = 6;
  for (int b = 0; b < 3; ++b) {
    Eigen::VectorXd precision = Eigen::VectorXd::Zero(KD), weighted = Eigen::VectorXd::Zero(KD);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
    int n_real = 0;
    for (int n = 0; n < T; ++n) {
      if (w.mask(n, b) == 0) continue;
      ++n_real;
      GmmEncoder<double> single(smallConfig(), rng);
      single = enc;
      Mat one_mask = Mat::Zero(T, 1);
      one_mask(T - 1, 0) = 1;
      Mat one = Mat::Zero(5, T);
      one.col(T - 1) = w.contexts.col(b * T + n);
      single.forward(one, one_mask);
      precision += single.variances().col(0).cwiseInverse();
      weighted += single.means().col(0).cwiseQuotient(single.variances().col(0));
      q += single.classProbs().col(0);
    }
    const Eigen::VectorXd var = precision.cwiseInverse();
    EXPECT_LT((enc.variances().col(b) - var).norm(), 1e-10 * var.norm()) << "window " << b;
    EXPECT_LT((enc.means().col(b) - var.cwiseProduct(weighted)).norm(), 1e-9) << "window " << b;
    EXPECT_LT((enc.classProbs().col(b) - q / n_real).norm(), 1e-12) << "window " << b;
  }
}

TEST(GmmEncoder, PermutationInvariantAndPaddingPositionFree) {
  std::mt19937_64 rng(2);
  GmmEncoder<double> enc(smallConfig(), rng);
  Windows w = randomWindows(1, rng);
  enc.forward(w.contexts, w.mask);
  const Mat q = enc.classProbs(), mu = enc.means(), var = enc.variances();
  Mat shuffled = w.contexts;
  shuffled.col(0).swap(shuffled.col(3));
  shuffled.col(1).swap(shuffled.col(2));
  enc.forward(shuffled, w.mask);
  EXPECT_LT((enc.classProbs() - q).norm(), 1e-12);
  EXPECT_LT((enc.means() - mu).norm(), 1e-12);
  EXPECT_LT((enc.variances() - var).norm(), 1e-12);
  // Padding entries hold garbage on purpose: the mask alone must decide.
  Mat garbage = w.contexts;
  Mat mask = w.mask;
  mask(0, 0) = 0;
  garbage.col(0).setConstant(1e3);
  enc.forward(garbage, mask);
  const Mat mu_masked = enc.means();
  garbage.col(0).setConstant(-7);
  enc.forward(garbage, mask);
  EXPECT_LT((enc.means() - mu_masked).norm(), 1e-12);
}

TEST(GmmEncoder, OneTransitionGivesItsOwnFactorAndEmptyGivesPrior) {
  std::mt19937_64 rng(3);
  GmmEncoder<double> enc(smallConfig(), rng);
  Mat ctx = Mat::Zero(5, 8);
  nn::fillNormal(ctx, rng);
  Mat mask = Mat::Zero(4, 2);
  mask(3, 0) = 1;  // window 0: one transition; window 1: none
  enc.forward(ctx, mask);
  EXPECT_GT(enc.variances()(0, 0), 0.0);
  // Window 0 equals the same transition in a full window of four copies, with the
  // variance times four (product of four equal factors).
  Mat four = ctx.col(3).replicate(1, 4);
  GmmEncoder<double> copy = enc;
  copy.forward(four, Mat::Ones(4, 1));
  EXPECT_LT((copy.means().col(0) - enc.means().col(0)).norm(), 1e-10);
  EXPECT_LT((4 * copy.variances().col(0) - enc.variances().col(0)).norm(), 1e-10);
  EXPECT_LT((copy.classProbs().col(0) - enc.classProbs().col(0)).norm(), 1e-12);
  // Empty window: uniform classes, prior means k and variance 0.5^2.
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(enc.classProbs()(k, 1), 1.0 / 3);
    for (int d = 0; d < 2; ++d) {
      EXPECT_DOUBLE_EQ(enc.means()(k * 2 + d, 1), k);
      EXPECT_DOUBLE_EQ(enc.variances()(k * 2 + d, 1), 0.25);
    }
  }
}

// Scalar loss of all three outputs with fixed random weights, for gradient checks.
struct OutputLoss {
  Mat wq, wm, wv;
  double operator()(const GmmEncoder<double>& e) const {
    return wq.cwiseProduct(e.classProbs()).sum() + wm.cwiseProduct(e.means()).sum() +
           wv.cwiseProduct(e.variances().array().log().matrix()).sum();
  }
};

void checkGradients() {
  std::mt19937_64 rng(4);
  GmmEncoder<double> enc(smallConfig(), rng);
  Windows w = randomWindows(3, rng);
  Mat mask = w.mask;
  mask.col(2).setZero();  // an empty window must not contribute
  OutputLoss loss{Mat(3, 3), Mat(6, 3), Mat(6, 3)};
  nn::fillNormal(loss.wq, rng);
  nn::fillNormal(loss.wm, rng);
  nn::fillNormal(loss.wv, rng);

  enc.zeroGrad();
  enc.forward(w.contexts, mask);
  enc.backward(loss.wq, loss.wm, loss.wv.cwiseQuotient(enc.variances()));
  auto params = enc.params();
  for (size_t i = 0; i < params.size(); ++i) {
    Eigen::Map<Mat> value(params[i].value, params[i].rows, params[i].cols);
    const Mat analytic = Eigen::Map<Mat>(params[i].grad, params[i].rows, params[i].cols);
    const Mat numeric = nn::numericalGradient(
        [&] {
          enc.forward(w.contexts, mask);
          return loss(enc);
        },
        value);
    // Central differences in double: error O(h^2) + rounding, far below 1e-6.
    EXPECT_LT(nn::gradientError(analytic, numeric), 1e-6) << "parameter " << i;
  }
}

TEST(GmmEncoder, GradientCheck) { checkGradients(); }

TEST(GmmEncoder, RejectsWrongShapes) {
  std::mt19937_64 rng(5);
  GmmEncoder<float> enc(smallConfig(), rng);
  EXPECT_THROW(enc.forward(nn::Matrix<float>::Zero(4, 8), nn::Matrix<float>::Ones(4, 2)),
               std::invalid_argument);
  EXPECT_THROW(enc.forward(nn::Matrix<float>::Zero(5, 7), nn::Matrix<float>::Ones(4, 2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
