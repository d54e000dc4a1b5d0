// Replay buffer: exact T-step contexts at episode boundaries, ring overwrite, next
// slots, sampling, snapshots, the previous-reward feature.
#include <cstring>

#include <gtest/gtest.h>

#include "cemrl/data/context_window.h"
#include "cemrl/data/replay_buffer.h"

namespace cemrl {
namespace {

// A transition whose every entry encodes (episode, step), so windows can be checked.
float code(uint64_t episode, int step) { return static_cast<float>(episode * 1000 + step); }

void addEpisode(ReplayBuffer& buffer, uint64_t episode, int steps) {
  for (int t = 1; t <= steps; ++t) {
    const float c = code(episode, t);
    buffer.add(episode, t, Eigen::VectorXf::Constant(2, c), Eigen::VectorXf::Constant(1, c), c,
               Eigen::VectorXf::Constant(2, c + 0.5f), t == steps, 0.0f);
  }
}

TEST(ReplayBuffer, ContextsStopAtEpisodeStartAndArePadded) {
  ReplayBuffer buffer(100, 2, 1, 1);
  addEpisode(buffer, 1, 5);
  addEpisode(buffer, 2, 6);
  const int T = 3;
  // Slot 5 is episode 2 step 1: no context, although episode 1 precedes it.
  // Slot 6 is episode 2 step 2: one context entry (step 1).
  // Slot 9 is episode 2 step 5: steps 2, 3, 4.
  const std::vector<int> slots = {5, 6, 9, 2};
  Eigen::MatrixXf features, mask;
  buffer.gatherContexts(slots, T, features, mask);
  ASSERT_EQ(features.rows(), buffer.featureDim());
  ASSERT_EQ(features.cols(), T * 4);
  EXPECT_EQ(mask.col(0).sum(), 0.0f);
  EXPECT_EQ(features.block(0, 0, features.rows(), T).cwiseAbs().sum(), 0.0f);
  EXPECT_EQ(mask.col(1), Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(features(0, 1 * T + 2), code(2, 1));
  EXPECT_EQ(mask.col(2), Eigen::Vector3f(1, 1, 1));
  for (int k = 0; k < T; ++k) {
    const float c = code(2, 2 + k);  // oldest first
    EXPECT_EQ(features(0, 2 * T + k), c);               // s
    EXPECT_EQ(features(2, 2 * T + k), c);               // a
    EXPECT_EQ(features(3, 2 * T + k), c);               // r
    EXPECT_EQ(features(4, 2 * T + k), c + 0.5f);        // s'
  }
  EXPECT_EQ(mask.col(3), Eigen::Vector3f(0, 1, 1));     // episode 1 step 3
  EXPECT_EQ(buffer.contextLength(9, 10), 4);
  EXPECT_EQ(buffer.contextLength(5, 10), 0);
}

TEST(ReplayBuffer, RingOverwriteNeverGivesStaleContext) {
  ReplayBuffer buffer(8, 2, 1, 1);
  addEpisode(buffer, 1, 6);
  addEpisode(buffer, 2, 6);  // overwrites episode 1 steps 1-4
  EXPECT_EQ(buffer.size(), 8);
  EXPECT_EQ(buffer.totalAdded(), 12u);
  // Oldest is episode 1 step 5; its predecessors were overwritten.
  const int oldest = buffer.slot(0);
  EXPECT_EQ(buffer.step(oldest), 5);
  EXPECT_EQ(buffer.contextLength(oldest, 4), 0);
  EXPECT_EQ(buffer.contextLength(buffer.slot(1), 4), 1);
  // The newest (episode 2 step 6) sees its 5 predecessors (T = 5), all of episode 2.
  const int newest = buffer.slot(7);
  EXPECT_EQ(buffer.contextLength(newest, 10), 5);
}

// The trainer's contexts and the acting window must agree entry for entry, or the
// encoder acts on features it never trained on.
TEST(ReplayBuffer, ContextsAreWhatTheActingWindowHolds) {
  ReplayBuffer buffer(100, 2, 1, 1);
  addEpisode(buffer, 1, 5);
  addEpisode(buffer, 2, 6);
  const int T = 3;
  const std::vector<int> slots = {6, 9};  // episode 2 steps 2 and 5
  Eigen::MatrixXf features, mask;
  buffer.gatherContexts(slots, T, features, mask);
  ContextWindow window(T, 2, 1);
  ASSERT_EQ(window.featureDim(), buffer.featureDim());
  auto push = [&](int step) {
    const float c = code(2, step);
    window.push(Eigen::VectorXf::Constant(2, c), Eigen::VectorXf::Constant(1, c), c,
                Eigen::VectorXf::Constant(2, c + 0.5f));
  };
  push(1);
  EXPECT_EQ(window.features(), features.middleCols(0, T));
  EXPECT_EQ(window.mask(), mask.col(0));
  for (int step = 2; step <= 4; ++step) push(step);
  EXPECT_EQ(window.features(), features.middleCols(T, T));
  EXPECT_EQ(window.mask(), mask.col(1));
}

TEST(ReplayBuffer, GapsInAnEpisodeCutTheWindow) {
  ReplayBuffer buffer(20, 2, 1, 1);
  const Eigen::VectorXf s = Eigen::VectorXf::Zero(2), a = Eigen::VectorXf::Zero(1);
  for (int t : {1, 2, 4, 5}) buffer.add(7, t, s, a, 0.0f, s, false);  // step 3 was lost
  EXPECT_EQ(buffer.contextLength(3, 5), 1);
  EXPECT_EQ(buffer.contextLength(2, 5), 0);
}

TEST(ReplayBuffer, InterleavedEpisodesFromSeveralRobotsKeepTheirContexts) {
  ReplayBuffer buffer(100, 2, 1, 1);
  for (int t = 1; t <= 6; ++t) {
    for (uint64_t robot : {11, 22}) {
      const float c = code(robot, t);
      buffer.add(robot, t, Eigen::VectorXf::Constant(2, c), Eigen::VectorXf::Constant(1, c), c,
                 Eigen::VectorXf::Constant(2, c), false);
    }
  }
  // Slot 10 is robot 11 step 6; its context is robot 11 steps 3, 4, 5.
  Eigen::MatrixXf features, mask;
  buffer.gatherContexts({10}, 3, features, mask);
  EXPECT_EQ(mask.col(0), Eigen::Vector3f(1, 1, 1));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(features(0, k), code(11, 3 + k));
  EXPECT_EQ(buffer.nextSlot(8), 10) << "robot 11 step 5 -> step 6, across robot 22's slot";
  EXPECT_EQ(buffer.nextSlot(11), 11);
}

TEST(ReplayBuffer, NextSlotStaysInTheEpisode) {
  ReplayBuffer buffer(100, 2, 1, 1);
  addEpisode(buffer, 1, 3);
  addEpisode(buffer, 2, 3);
  EXPECT_EQ(buffer.nextSlot(0), 1);
  EXPECT_EQ(buffer.nextSlot(2), 2) << "last step of episode 1";
  EXPECT_EQ(buffer.nextSlot(5), 5) << "newest transition";
}

TEST(ReplayBuffer, SamplingIsSeededAndHonoursMinimumContext) {
  ReplayBuffer buffer(100, 2, 1, 1);
  for (uint64_t e = 1; e <= 5; ++e) addEpisode(buffer, e, 10);
  std::mt19937_64 rng_a(3), rng_b(3);
  std::vector<int> a, b;
  buffer.sample(64, rng_a, a, 1);
  buffer.sample(64, rng_b, b, 1);
  EXPECT_EQ(a, b);
  for (int s : a) EXPECT_GE(buffer.step(s), 2);
}

TEST(ReplayBuffer, RejectsBadTransitions) {
  ReplayBuffer buffer(10, 2, 1, 1);
  const Eigen::VectorXf s = Eigen::VectorXf::Zero(2), a = Eigen::VectorXf::Zero(1);
  EXPECT_THROW(buffer.add(1, 1, Eigen::VectorXf::Zero(3), a, 0.0f, s, false), std::invalid_argument);
  EXPECT_THROW(buffer.add(1, 1, s, Eigen::VectorXf::Zero(2), 0.0f, s, false), std::invalid_argument);
  EXPECT_THROW(buffer.add(1, 1, s, a, std::nanf(""), s, false), std::invalid_argument);
  EXPECT_THROW(buffer.add(1, 0, s, a, 0.0f, s, false), std::invalid_argument);
  EXPECT_THROW(buffer.add(1, 1, s, a, 0.0f, s, false, 0.0f, -2), std::invalid_argument);
  EXPECT_THROW(buffer.add(1, 1, s, a, 0.0f, s, false, 0.0f, 128), std::invalid_argument);
  EXPECT_EQ(buffer.size(), 0);
}

TEST(ReplayBuffer, SnapshotRoundTripAndRefusals) {
  ReplayBuffer buffer(8, 2, 1, 1);
  addEpisode(buffer, 1, 6);
  addEpisode(buffer, 2, 5);
  buffer.latents()(0, 3) = 0.25f;
  const std::vector<uint8_t> image = buffer.serialize();
  ReplayBuffer copy(8, 2, 1, 1);
  copy.deserialize(image);
  EXPECT_EQ(copy.size(), buffer.size());
  EXPECT_EQ(copy.totalAdded(), buffer.totalAdded());
  EXPECT_EQ(copy.states(), buffer.states());
  EXPECT_EQ(copy.latents()(0, 3), 0.25f);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(copy.contextLength(i, 4), buffer.contextLength(i, 4));

  ReplayBuffer other(16, 2, 1, 1);
  EXPECT_THROW(other.deserialize(image), std::runtime_error);
  std::vector<uint8_t> cut(image.begin(), image.begin() + image.size() / 2);
  ReplayBuffer target(8, 2, 1, 1);
  addEpisode(target, 9, 2);
  EXPECT_THROW(target.deserialize(cut), std::runtime_error);
  EXPECT_EQ(target.size(), 2) << "a refused snapshot leaves the buffer as it was";
}

// Class supervision reads the base task of every transition, also after a resume; a
// snapshot written before the column existed (magic "PBRC") still loads, base tasks -1.
TEST(ReplayBuffer, BaseTasksSurviveSnapshotsAndOldImagesLoad) {
  ReplayBuffer buffer(8, 2, 1, 1);
  const Eigen::VectorXf s = Eigen::VectorXf::Zero(2), a = Eigen::VectorXf::Zero(1);
  for (int t = 1; t <= 8; ++t) buffer.add(1, t, s, a, 0.0f, s, false, 0.0f, t % 3 - 1);
  ReplayBuffer copy(8, 2, 1, 1);
  copy.deserialize(buffer.serialize());
  for (int i = 0; i < 8; ++i) EXPECT_EQ(copy.baseTask(i), (i + 1) % 3 - 1) << "slot " << i;

  // The old layout: the same image without the base-task bytes (after task_param).
  std::vector<uint8_t> old = buffer.serialize();
  const size_t n = 8, header = 4 + 6 * 4 + 8;
  const size_t base_at = header + (2 + 1 + 2 + 1) * 4 * n + 4 * n + n + 8 * n + 4 * n + 4 * n;
  old.erase(old.begin() + static_cast<long>(base_at), old.begin() + static_cast<long>(base_at + n));
  const uint32_t v1 = 0x43524250;
  std::memcpy(old.data(), &v1, sizeof v1);
  ReplayBuffer from_old(8, 2, 1, 1);
  from_old.deserialize(old);
  EXPECT_EQ(from_old.size(), 8);
  EXPECT_EQ(from_old.step(7), 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(from_old.baseTask(i), -1);
}

}  // namespace
}  // namespace cemrl
