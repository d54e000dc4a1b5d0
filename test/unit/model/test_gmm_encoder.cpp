// GMM encoder: fusion with masks (closed form, permutation invariance, one transition
// gives its own factor, empty window gives the prior) and gradient checks.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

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

void checkGradients(int B, int threads) {
  std::mt19937_64 rng(4);
  EncoderConfig config = smallConfig();
  config.threads = threads;
  GmmEncoder<double> enc(config, rng);
  Windows w = randomWindows(B, rng);
  Mat mask = w.mask;
  mask.col(2).setZero();  // an empty window must not contribute
  OutputLoss loss{Mat(3, B), Mat(6, B), Mat(6, B)};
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

TEST(GmmEncoder, GradientCheck) { checkGradients(3, 1); }

// From kSplitColumns columns on, the MLP runs as two halves (the second on a replica).
TEST(GmmEncoder, GradientCheckOfTheSplitForward) {
  static_assert(130 * 4 >= GmmEncoder<double>::kSplitColumns);
  checkGradients(130, 1);
  checkGradients(130, 2);
}

// The split gives the bits of one thread with two, and what the two halves of the
// windows give through the unsplit path (outputs, and the sum of their gradients).
TEST(GmmEncoder, SplitForwardIsThreadIndependentAndMatchesItsHalves) {
  std::mt19937_64 data_rng(9);
  const int B = 160;  // 640 columns, split at window 80
  Windows w = randomWindows(B, data_rng);
  nn::Matrix<float> contexts = w.contexts.cast<float>(), mask = w.mask.cast<float>();
  nn::Matrix<float> dq(3, B), dm(6, B), dv(6, B);
  nn::fillNormal(dq, data_rng);
  nn::fillNormal(dm, data_rng);
  nn::fillNormal(dv, data_rng);
  auto run = [&](int threads, int first, int count) {
    EncoderConfig config = smallConfig();
    config.threads = threads;
    std::mt19937_64 rng(10);
    auto enc = std::make_unique<GmmEncoder<float>>(config, rng);
    enc->zeroGrad();
    enc->forward(contexts.middleCols(first * 4, count * 4), mask.middleCols(first, count));
    enc->backward(dq.middleCols(first, count), dm.middleCols(first, count),
                  dv.middleCols(first, count));
    return enc;
  };
  auto grads = [](GmmEncoder<float>& e) {
    std::vector<float> g;
    for (const auto& p : e.params()) g.insert(g.end(), p.grad, p.grad + p.size());
    return g;
  };
  const auto one = run(1, 0, B), two = run(2, 0, B);
  EXPECT_EQ(two->threads(), 2);
  EXPECT_EQ(one->means(), two->means());
  EXPECT_EQ(one->variances(), two->variances());
  EXPECT_EQ(one->classProbs(), two->classProbs());
  EXPECT_EQ(grads(*one), grads(*two));

  const auto left = run(1, 0, B / 2), right = run(1, B / 2, B / 2);
  EXPECT_TRUE(one->means().leftCols(B / 2).isApprox(left->means(), 1e-6f));
  EXPECT_TRUE(one->means().rightCols(B / 2).isApprox(right->means(), 1e-6f));
  EXPECT_TRUE(one->classProbs().rightCols(B / 2).isApprox(right->classProbs(), 1e-6f));
  const std::vector<float> g = grads(*one), gl = grads(*left), gr = grads(*right);
  ASSERT_EQ(g.size(), gl.size());
  double err = 0, norm = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    err += std::pow(g[i] - (gl[i] + gr[i]), 2);
    norm += std::pow(g[i], 2);
  }
  EXPECT_LT(std::sqrt(err / norm), 1e-5);
}

// The hidden path (encodeHidden, then forwardFromHidden on the windows' hidden features)
// gives forward()'s bits on split batches too, where the 3 + 2*6 = 15-row head is Eigen's
// product, whose rounding of a column depends on its place in the product: forwardFromHidden
// must run it on forward()'s halves. Where the hidden products are not exact (no float
// kernel in the build) only to rounding.
TEST(GmmEncoder, HiddenPathGivesForwardsBitsOnSplitBatches) {
  std::mt19937_64 data_rng(12);
  // 524 columns (halves of 262, past the head's last full 4-column panel, which Eigen's
  // product rounds apart), 508 and 80: split, just not, and small.
  for (int B : {131, 127, 20}) {
    Windows w = randomWindows(B, data_rng);
    const nn::Matrix<float> contexts = w.contexts.cast<float>(), mask = w.mask.cast<float>();
    for (int threads : {1, 2}) {
      SCOPED_TRACE(testing::Message() << "B " << B << " threads " << threads);
      EncoderConfig config = smallConfig();
      config.hidden = {40, 32};  // our float kernel's rows
      config.threads = threads;
      std::mt19937_64 rng(13);
      GmmEncoder<float> whole(config, rng), parts(whole);
      whole.forward(contexts, mask);
      nn::Matrix<float> hidden;
      parts.encodeHidden(contexts, contexts.cols(), hidden);
      parts.forwardFromHidden(hidden, mask);
      if (parts.encodesColumnsExactly(contexts.cols())) {
        EXPECT_EQ(whole.means(), parts.means());
        EXPECT_EQ(whole.variances(), parts.variances());
        EXPECT_EQ(whole.classProbs(), parts.classProbs());
      } else {
        EXPECT_TRUE(whole.means().isApprox(parts.means(), 1e-5f));
      }
      EXPECT_THROW(parts.backward(whole.classProbs(), whole.means(), whole.variances()),
                   std::logic_error);
    }
  }
}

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
