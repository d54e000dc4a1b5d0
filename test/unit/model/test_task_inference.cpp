// Online task inference: encoding only the new transitions of a tick must give the
// belief of encoding the whole window (what the trainer, the evaluator and the nodes
// relied on before the window kept its hidden features), across episode starts, ticks
// that skip infer(), and rejected transitions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cemrl/data/context_window.h"
#include "cemrl/data/normalizer.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/model/task_inference.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/sgemm_blocked.h"

namespace cemrl {
namespace {

constexpr int kObs = 6, kAction = 3;

EncoderConfig tickConfig(int T, std::vector<int> hidden) {
  EncoderConfig c;
  c.input_dim = TransitionFeatures{kObs, kAction}.dim();
  c.hidden = std::move(hidden);
  c.num_classes = 2;
  c.latent_dim = 2;
  c.context_length = T;
  return c;
}

// The belief the way TaskInference computed it before: the whole window, every tick.
Belief wholeWindowBelief(GmmEncoder<float>& encoder, const Normalizer& normalizer,
                         const ContextWindow& window) {
  Eigen::MatrixXf normalised = window.features();
  normalizer.applyMasked(normalised, window.mask());
  encoder.forward(normalised, window.mask());
  Belief b;
  readBelief(encoder, 0, window.length(), b);
  return b;
}

// Bit for bit where every hidden product runs on our float kernel, else to float rounding.
void expectSameBelief(const Belief& got, const Belief& want, bool exact, int tick) {
  ASSERT_EQ(got.context_length, want.context_length) << "tick " << tick;
  ASSERT_EQ(got.most_likely_class, want.most_likely_class) << "tick " << tick;
  auto same = [&](const Eigen::VectorXf& a, const Eigen::VectorXf& b, const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      if (exact) {
        EXPECT_EQ(a[i], b[i]) << what << "[" << i << "], tick " << tick;
      } else {
        EXPECT_NEAR(a[i], b[i], 1e-5f * (1.0f + std::abs(b[i])))
            << what << "[" << i << "], tick " << tick;
      }
    }
  };
  same(got.class_probs, want.class_probs, "class_probs");
  same(got.means, want.means, "means");
  same(got.variances, want.variances, "variances");
  same(got.z, want.z, "z");
  same(got.z_variance, want.z_variance, "z_variance");
}

struct Tick {
  Eigen::VectorXf s = Eigen::VectorXf(kObs), a = Eigen::VectorXf(kAction),
                  s_next = Eigen::VectorXf(kObs);
  float r = 0;
};

Tick randomTick(std::mt19937_64& rng) {
  Tick t;
  nn::fillNormal(t.s, rng);
  nn::fillUniform(t.a, rng, -1.0, 1.0);
  nn::fillNormal(t.s_next, rng);
  t.r = static_cast<float>(nn::standardNormal(rng));
  return t;
}

void checkAgainstWholeWindow(int T, std::vector<int> hidden, bool exact) {
  std::mt19937_64 rng(11);
  GmmEncoder<float> encoder(tickConfig(T, std::move(hidden)), rng);
  const int F = encoder.config().input_dim;
  Normalizer normalizer(F);
  Eigen::VectorXf mean(F), stddev(F);
  nn::fillNormal(mean, rng);
  nn::fillUniform(stddev, rng, 0.5, 2.0);
  normalizer.set(mean, stddev);

  TaskInference inference(encoder, normalizer, kObs, kAction);
  ContextWindow reference(T, kObs, kAction);
  ASSERT_EQ(inference.window().featureDim(), F);
  int tick = 0;
  expectSameBelief(inference.infer(), wholeWindowBelief(encoder, normalizer, reference), exact,
                   tick);
  // Episodes shorter than, about and beyond the window; in the third, infer() is skipped
  // for a run of ticks longer than T (as after a reload that carries a full window over).
  const int lengths[] = {T / 2 + 1, T + 3, 3 * T};
  for (int episode = 0; episode < 3; ++episode) {
    inference.reset();
    reference.clear();
    for (int k = 0; k < lengths[episode]; ++k, ++tick) {
      const Tick t = randomTick(rng);
      inference.observe(t.s, t.a, t.r, t.s_next);
      reference.push(t.s, t.a, t.r, t.s_next);
      const bool skip = episode == 2 && k >= 2 && k < T + 4;
      if (skip) continue;
      expectSameBelief(inference.infer(), wholeWindowBelief(encoder, normalizer, reference), exact,
                       tick);
      if (::testing::Test::HasFailure()) return;
    }
  }
  // Twice in a row without a new transition: the same belief.
  const Belief once = inference.infer();
  expectSameBelief(inference.infer(), once, true, tick);
}

// Whether the window's hidden products (width x T x the layer's input) all run on our
// kernel, as gemm routes them; with T = 1 the window and the tick both take Eigen's
// matrix-vector product, the same sums.
bool exactOnThisBuild(int T, const std::vector<int>& hidden) {
  if (!nn::haveSgemmKernel()) return false;
  if (T == 1) return true;
  int input = TransitionFeatures{kObs, kAction}.dim();
  for (int width : hidden) {
    if (!nn::sgemmKernelPays(width, T, input, false, false)) return false;
    input = width;
  }
  return true;
}

TEST(TaskInference, NewTransitionsOnlyGiveTheWholeWindowsBelief) {
  // Widths of 32 or more run on our kernel where the build has one (AVX2: from 16 rows,
  // AVX-512: from 32); 24 only on AVX2's.
  for (const auto& [T, hidden] : std::vector<std::pair<int, std::vector<int>>>{
           {10, {40, 24, 32}}, {10, {40, 48, 32}}, {32, {48, 40}}, {1, {24, 24}}}) {
    checkAgainstWholeWindow(T, hidden, exactOnThisBuild(T, hidden));
  }
  if (nn::haveSgemmKernel()) {
    EXPECT_TRUE(exactOnThisBuild(10, {40, 48, 32}));
    EXPECT_TRUE(exactOnThisBuild(10, {200, 200, 200}));  // the shipped encoders
  }
  // Deeper than one of our kernel's depth blocks (256): a matrix-vector product would
  // sum in another order here.
  checkAgainstWholeWindow(10, {300, 470}, nn::haveSgemmKernel());
}

TEST(TaskInference, NarrowLayersOnEigensKernelAgreeToRounding) {
  checkAgainstWholeWindow(10, {8, 7}, false);
}

TEST(TaskInference, RejectedTransitionLeavesTheBeliefAsItWas) {
  std::mt19937_64 rng(3);
  GmmEncoder<float> encoder(tickConfig(5, {32, 32}), rng);
  Normalizer normalizer(2 * kObs + kAction + 1);
  TaskInference inference(encoder, normalizer, kObs, kAction);
  for (int k = 0; k < 3; ++k) {
    const Tick t = randomTick(rng);
    inference.observe(t.s, t.a, t.r, t.s_next);
  }
  const Belief before = inference.infer();
  Tick bad = randomTick(rng);
  bad.s_next[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(inference.observe(bad.s, bad.a, bad.r, bad.s_next), std::invalid_argument);
  EXPECT_THROW(inference.observe(bad.s.head(kObs - 1), bad.a, bad.r, bad.s), std::invalid_argument);
  expectSameBelief(inference.infer(), before, true, 0);
  EXPECT_EQ(inference.window().length(), 3);
}

TEST(GmmEncoder, BackwardRefusesToFollowTheTickPath) {
  std::mt19937_64 rng(4);
  GmmEncoder<float> encoder(tickConfig(4, {16, 16}), rng);
  const Eigen::MatrixXf mask = Eigen::MatrixXf::Ones(4, 1);
  Eigen::MatrixXf hidden(16, 4);
  nn::fillNormal(hidden, rng);
  encoder.forwardFromHidden(hidden, mask);
  const Eigen::MatrixXf dq = Eigen::MatrixXf::Zero(2, 1), dm = Eigen::MatrixXf::Zero(4, 1);
  EXPECT_THROW(encoder.backward(dq, dm, dm), std::logic_error);
  EXPECT_THROW(encoder.forwardFromHidden(hidden.topRows(15), mask), std::invalid_argument);
  Eigen::MatrixXf out;
  EXPECT_THROW(encoder.encodeHidden(hidden.topRows(15), 4, out), std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
