// Relabelling from each transition's hidden features (Relabeler::relabel) must write the
// latents of encoding every window whole (relabelByWindows, the algorithm training runs
// were made with) bit for bit: on a wrapped ring of interleaved episodes of many lengths,
// shorter than T among them, with a dropped step, for 1 and 2 threads, K and D of 1 and
// 2, fp32 and bf16 products, and batches with and without the encoder's column split.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <iterator>
#include <random>
#include <stdexcept>
#include <vector>

#include "cemrl/data/normalizer.h"
#include "cemrl/data/replay_buffer.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/nn/gemm_bf16.h"
#include "cemrl/nn/sgemm_blocked.h"
#include "cemrl/train/relabeler.h"

namespace cemrl {
namespace {

constexpr int kObs = 5, kAction = 2, kT = 10, kCapacity = 2301;

// Two robots adding one transition each in turn, every robot running episodes of the
// lengths below one after the other: their transitions interleave in the ring, and
// 3000-odd of them wrap a ring of kCapacity (the oldest episodes lose their first steps).
// Episode 7 of robot 0 drops its step 5: its window stops there.
void fill(ReplayBuffer& buffer) {
  static const int kLengths[] = {1, 3, 9, 10, 11, 25, 2, 140, 7, 60, 4, 333, 5, 12, 200};
  std::mt19937_64 rng(7);
  std::normal_distribution<float> normal;
  struct Robot {
    int episode = 0, step = 0;
  } robots[2];
  Eigen::VectorXf state(kObs), next(kObs), action(kAction);
  for (int added = 0; added < 3100; ++added) {
    const int r = added % 2;
    Robot& robot = robots[r];
    const int length = kLengths[(robot.episode * 5 + r * 3) % std::size(kLengths)];
    if (robot.step == length) {
      ++robot.episode;
      robot.step = 0;
      continue;
    }
    ++robot.step;
    if (r == 0 && robot.episode == 7 && robot.step == 5) continue;  // dropped
    for (int i = 0; i < kObs; ++i) state[i] = normal(rng), next[i] = normal(rng);
    for (int i = 0; i < kAction; ++i) action[i] = normal(rng);
    const uint64_t id = 2 * static_cast<uint64_t>(robot.episode) + r + 1;
    buffer.add(id, robot.step, state, action, normal(rng), next, robot.step == length);
  }
}

EncoderConfig encoderConfig(int K, int D, std::vector<int> hidden) {
  EncoderConfig c;
  c.input_dim = TransitionFeatures{kObs, kAction}.dim();
  c.hidden = std::move(hidden);
  c.num_classes = K;
  c.latent_dim = D;
  c.context_length = kT;
  c.learned_prior = K == 2;  // the learned prior's fusion path too
  return c;
}

// The first slot whose latents differ in any bit, or -1.
int firstDifference(const ReplayBuffer& a, const ReplayBuffer& b) {
  for (int s = 0; s < a.capacity(); ++s) {
    if (std::memcmp(a.latents().col(s).data(), b.latents().col(s).data(),
                    sizeof(float) * a.latentDim()) != 0) {
      return s;
    }
  }
  return -1;
}

void expectSameLatents(const std::vector<int>& hidden, int K, int D, int threads,
                       nn::Precision precision, int batch_size) {
  SCOPED_TRACE(testing::Message() << "K " << K << " D " << D << " threads " << threads << " "
                                  << nn::precisionName(precision) << " batch " << batch_size);
  ReplayBuffer reference(kCapacity, kObs, kAction, D);
  fill(reference);
  ASSERT_EQ(reference.size(), kCapacity);
  ASSERT_GT(reference.totalAdded(), static_cast<uint64_t>(kCapacity));  // wrapped
  ReplayBuffer fast = reference;
  Normalizer normalizer(reference.featureDim());
  normalizer.fit(reference);
  std::mt19937_64 init(11 + K + 2 * D);
  GmmEncoder<float> encoder(encoderConfig(K, D, hidden), init);
  encoder.setThreads(threads);
  // Weights moved since construction, as training moves them: the replica of a split
  // half must be given them.
  std::normal_distribution<float> step(0.0f, 0.01f);
  for (const auto& p : encoder.params()) {
    for (nn::Index i = 0; i < p.size(); ++i) p.value[i] += step(init);
  }
  encoder.refreshPrior();

  nn::ScopedGemmPrecision scope(precision);
  // relabel first: relabelByWindows' forward() would bring the replica up to date.
  Relabeler(batch_size).relabel(fast, encoder, normalizer);
  Relabeler(batch_size).relabelByWindows(reference, encoder, normalizer);
  EXPECT_EQ(firstDifference(reference, fast), -1);
  // Not vacuous: every stored transition got a finite z, and they are not all one value.
  EXPECT_TRUE(fast.latents().allFinite());
  EXPECT_GT(fast.latents().maxCoeff(), fast.latents().minCoeff());
}

TEST(Relabeler, TransitionsOnceGiveTheLatentsOfWholeWindows) {
  // Hidden widths of 32 and more run on our float kernel; 40 leaves a row tail.
  const std::vector<int> hidden = {200, 40};
  for (nn::Precision precision : {nn::Precision::Fp32, nn::Precision::Bf16}) {
    nn::ScopedGemmPrecision scope(precision);
    // Where this holds relabel takes its own path; elsewhere it falls back to windows.
    if (nn::haveSgemmKernel() || precision == nn::Precision::Bf16) {
      std::mt19937_64 init(1);
      GmmEncoder<float> encoder(encoderConfig(1, 1, hidden), init);
      EXPECT_TRUE(encoder.encodesColumnsExactly(kT * 1024));
      EXPECT_TRUE(encoder.encodesColumnsExactly(kT * 37));
      EXPECT_TRUE(encoder.encodesColumnsExactly(kT));
    }
  }
  for (nn::Precision precision : {nn::Precision::Fp32, nn::Precision::Bf16}) {
    for (int threads : {1, 2}) {
      for (int K : {1, 2}) {
        for (int D : {1, 2}) {
          // 1024: full split batches and a short last one (253 targets); 53 and 51: just
          // over and under kSplitColumns (530 and 510 columns); 37: never split. Odd
          // halves (1265, 265 columns) put columns past the head's last full 4-column
          // panel, which Eigen's product rounds apart.
          for (int batch : {1024, 53, 51, 37}) {
            expectSameLatents(hidden, K, D, threads, precision, batch);
            if (HasFailure()) return;
          }
        }
      }
    }
  }
}

TEST(Relabeler, NarrowLayersFallBackToWholeWindows) {
  // Under the float kernel's rows the hidden products are Eigen's, whose columns depend
  // on their neighbours: relabel must take relabelByWindows' path, bits and all.
  std::mt19937_64 init(1);
  GmmEncoder<float> encoder(encoderConfig(2, 2, {8, 7}), init);
  EXPECT_FALSE(encoder.encodesColumnsExactly(kT * 1024));
  for (int threads : {1, 2}) expectSameLatents({8, 7}, 2, 2, threads, nn::Precision::Fp32, 1024);
}

TEST(Relabeler, RejectsAnEmptyBatch) {
  EXPECT_THROW(Relabeler relabeler(0), std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
