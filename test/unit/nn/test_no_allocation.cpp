// Hot paths must not touch the heap at constant batch size (page faults cost about
// 10 us each on the target VMs). This binary interposes malloc/calloc/realloc (glibc:
// the executable's definitions win over libc's, and forward to __libc_*), so it sees
// operator new and Eigen's aligned_malloc alike. Only this test file does this.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <random>

#include "cemrl/data/normalizer.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/model/task_inference.h"
#include "cemrl/nn/adam.h"
#include "cemrl/nn/categorical_kl.h"
#include "cemrl/nn/gaussian_fusion.h"
#include "cemrl/nn/gaussian_kl.h"
#include "cemrl/nn/gaussian_sample.h"
#include "cemrl/nn/identity.h"
#include "cemrl/nn/linear.h"
#include "cemrl/nn/mlp.h"
#include "cemrl/nn/mse_loss.h"
#include "cemrl/nn/polyak_update.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/relu.h"
#include "cemrl/nn/softmax.h"
#include "cemrl/nn/softplus.h"
#include "cemrl/nn/softplus_variance.h"
#include "cemrl/nn/tanh.h"
#include "cemrl/nn/tanh_gaussian.h"

#include "../allocation_counter.h"

using namespace cemrl::nn;
using Mat = Matrix<float>;
using Row = RowVector<float>;

namespace {
// Runs step once to size the buffers, then counts the allocations of three more runs.
template <typename Step>
long allocationsInSteadyState(Step&& step) {
  step();
  const long before = g_allocations.load();
  for (int i = 0; i < 3; ++i) step();
  return g_allocations.load() - before;
}

Mat randn(Index r, Index c, std::mt19937_64& rng) {
  Mat m(r, c);
  fillNormal(m, rng);
  return m;
}
}  // namespace

TEST(NoAllocation, CounterWorks) {
  // The test must be able to fail: a fresh matrix is counted.
  const long before = g_allocations.load();
  Mat m(100, 100);
  m.setZero();
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_GT(allocationsInSteadyState([] { Mat x = Mat::Ones(10, 10); (void)x; }), 0);
}

TEST(NoAllocation, BatchSizeChangeReallocatesThenSettles) {
  std::mt19937_64 rng(1);
  Linear<float> l(8, 4);
  l.initWeightsUniform(rng, 0.3f);
  const Mat x1 = randn(8, 16, rng), x2 = randn(8, 32, rng);
  l.forward(x1);
  const float* p1 = l.output().data();
  l.forward(x1);
  EXPECT_EQ(l.output().data(), p1);  // same batch size: same buffer
  const long before = g_allocations.load();
  l.forward(x2);
  EXPECT_GT(g_allocations.load() - before, 0);  // new batch size: reallocated once
  EXPECT_EQ(allocationsInSteadyState([&] { l.forward(x2); }), 0);
}

TEST(NoAllocation, MlpTrainingStepWithAdamAndPolyak) {
  // The platform benchmark's shape: 23 -> 3 x 300 -> 12, batch 256, float.
  std::mt19937_64 rng(2);
  Mlp<float> net({23, 300, 300, 300, 12}, rng);
  Mlp<float> target = net;
  Adam<float> adam(net.params(), 3e-4);
  auto params = net.params(), target_params = target.params();
  const Mat x = randn(23, 256, rng), y = randn(12, 256, rng);
  MseLoss<float> mse;
  const float* out = nullptr;
  const float* dx = nullptr;
  auto step = [&] {
    adam.zeroGrad();
    mse.forward(net.forward(x), y);
    dx = net.backward(mse.backward()).data();
    adam.step();
    polyakUpdate(target_params, params, 5e-3f);
    out = net.output().data();
  };
  step();
  const float* out0 = out;
  const float* dx0 = dx;
  EXPECT_EQ(allocationsInSteadyState(step), 0);
  EXPECT_EQ(out, out0);
  EXPECT_EQ(dx, dx0);
}

TEST(NoAllocation, BatchOneForward) {
  std::mt19937_64 rng(3);
  Mlp<float> policy({21, 300, 300, 300, 12}, rng);
  const Mat s = randn(21, 1, rng);
  EXPECT_EQ(allocationsInSteadyState([&] { policy.forward(s); }), 0);
}

TEST(NoAllocation, ActivationsAndHeads) {
  std::mt19937_64 rng(4);
  const Mat x = randn(6, 64, rng), d = randn(6, 64, rng);
  const Row dr = randn(1, 64, rng);
  ReLU<float> relu;
  Tanh<float> tanh_layer;
  Softplus<float> softplus;
  Identity<float> identity;
  Softmax<float> softmax;
  SoftplusVariance<float> var_head;
  TanhGaussian<float> policy_head;
  CategoricalKl<float> cat_kl;
  EXPECT_EQ(allocationsInSteadyState([&] { relu.forward(x); relu.backward(d); }), 0);
  EXPECT_EQ(allocationsInSteadyState([&] { tanh_layer.forward(x); tanh_layer.backward(d); }), 0);
  EXPECT_EQ(allocationsInSteadyState([&] { softplus.forward(x); softplus.backward(d); }), 0);
  EXPECT_EQ(allocationsInSteadyState([&] { identity.forward(x); identity.backward(d); }), 0);
  EXPECT_EQ(allocationsInSteadyState([&] { softmax.forward(x); softmax.backward(d); }), 0);
  EXPECT_EQ(allocationsInSteadyState([&] { var_head.forward(x); var_head.backward(d); }), 0);
  EXPECT_EQ(allocationsInSteadyState([&] {
              policy_head.forward(x, x, d);
              policy_head.backward(d, dr);
              policy_head.deterministic(x);
            }),
            0);
  const Mat q = softmax.forward(x);
  EXPECT_EQ(allocationsInSteadyState([&] { cat_kl.forward(q); cat_kl.backward(dr); }), 0);
}

TEST(NoAllocation, EncoderTerms) {
  // K = 2 classes, D = 1, T = 10 context transitions, batch 256.
  std::mt19937_64 rng(5);
  const Index r = 2, n = 10, b = 256;
  const Mat means = randn(r, n * b, rng);
  Mat vars = randn(r, n * b, rng);
  vars = vars.array().abs() + 0.1f;
  const Mat eps = randn(r, b, rng), d = randn(r, b, rng);
  const Mat prior_mean = randn(r, 1, rng), prior_std = Mat::Constant(r, 1, 0.5f);
  GaussianFusion<float> fusion(n);
  GaussianSample<float> sample;
  GaussianKl<float> kl;
  MseLoss<float> mse;
  const Row w = Row::Constant(b, 0.5f);
  EXPECT_EQ(allocationsInSteadyState([&] {
              fusion.forward(means, vars);
              sample.forward(fusion.mean(), fusion.variance(), eps);
              kl.forward(fusion.mean(), fusion.variance(), prior_mean, prior_std);
              kl.backward(d);
              sample.backward(d);
              fusion.backward(sample.meanGrad(), sample.varianceGrad());
              mse.forwardPerSample(sample.sample(), d);
              mse.backwardPerSample(w);
            }),
            0);
}

TEST(NoAllocation, BeliefTick) {
  // One tick of the inference node: a new transition into the window, then the belief.
  std::mt19937_64 rng(6);
  cemrl::EncoderConfig config;
  config.input_dim = 47;
  config.num_classes = 2;
  config.context_length = 10;
  cemrl::GmmEncoder<float> encoder(config, rng);
  cemrl::Normalizer normalizer(47);
  cemrl::TaskInference inference(encoder, normalizer, 20, 6);
  const Eigen::VectorXf s = Eigen::VectorXf::Ones(20), a = Eigen::VectorXf::Zero(6);
  for (int k = 0; k < 12; ++k) inference.observe(s, a, 0.5f, s);  // a full window
  inference.infer();  // encodes the whole window once; from here on one column a tick
  EXPECT_EQ(allocationsInSteadyState([&] {
              inference.observe(s, a, 0.5f, s);
              inference.infer();
            }),
            0);
}
