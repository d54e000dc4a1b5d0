// The policy's stamp pairing (belief_pairing.h) without ROS: either order of arrival,
// timeouts onto the last belief or the prior, episode ends, out-of-order stamps, late
// beliefs, bounded queues.
#include <gtest/gtest.h>

#include <vector>

#include "cemrl_ros/belief_pairing.h"

namespace {

using cemrl_ros::BeliefPairing;
using cemrl_ros::BeliefSource;
using cemrl_ros::PairingKey;
using Pairing = BeliefPairing<int>;  // the payload: the transition's number

struct Answer {
  int transition;
  float z;
  BeliefSource source;
  double received;
};

class BeliefPairingTest : public testing::Test {
 protected:
  // Exact in binary, so that `received + kTimeout` is due exactly then.
  static constexpr double kTimeout = 0.125;
  BeliefPairingTest()
      : pairing_(kTimeout, [this](const int& t, const Eigen::VectorXf& z, BeliefSource s,
                                  double received) {
          answers_.push_back({t, z(0), s, received});
        }) {
    pairing_.setPrior(z(-1.0f));
  }
  static Eigen::VectorXf z(float value) { return Eigen::VectorXf::Constant(1, value); }
  // Transition n: stamp n ms, episode `episode`.
  bool transition(int n, double received, uint32_t episode = 1, bool reset = false,
                  bool final = false) {
    return pairing_.onTransition(n, PairingKey{stamp(n), episode, reset, final}, received);
  }
  Pairing::BeliefFate belief(int n, float value, uint32_t episode = 1) {
    return pairing_.onBelief(stamp(n), episode, z(value));
  }
  static uint64_t stamp(int n) { return 1000000ull * static_cast<uint64_t>(n); }

  Pairing pairing_;
  std::vector<Answer> answers_;
};

TEST_F(BeliefPairingTest, TransitionFirstThenItsBelief) {
  EXPECT_TRUE(transition(1, 10.0));
  EXPECT_TRUE(answers_.empty()) << "answered before its belief";
  ASSERT_TRUE(pairing_.nextDue());
  EXPECT_DOUBLE_EQ(*pairing_.nextDue(), 10.0 + kTimeout);
  EXPECT_EQ(belief(1, 0.5f), Pairing::BeliefFate::Paired);
  ASSERT_EQ(answers_.size(), 1u);
  EXPECT_EQ(answers_[0].transition, 1);
  EXPECT_EQ(answers_[0].z, 0.5f);
  EXPECT_EQ(answers_[0].source, BeliefSource::Own);
  EXPECT_EQ(answers_[0].received, 10.0);
  EXPECT_FALSE(pairing_.nextDue());
  pairing_.expire(20.0);
  EXPECT_EQ(answers_.size(), 1u) << "answered twice";
}

TEST_F(BeliefPairingTest, BeliefFirstThenItsTransition) {
  EXPECT_EQ(belief(1, 0.5f), Pairing::BeliefFate::Early);
  EXPECT_TRUE(answers_.empty());
  EXPECT_TRUE(transition(1, 10.0));
  ASSERT_EQ(answers_.size(), 1u);
  EXPECT_EQ(answers_[0].z, 0.5f);
  EXPECT_EQ(answers_[0].source, BeliefSource::Own);
  EXPECT_EQ(pairing_.pending(), 0u);
}

TEST_F(BeliefPairingTest, TimeoutActsOnTheLastBeliefOfTheEpisode) {
  transition(1, 10.0);
  belief(1, 0.5f);
  transition(2, 10.25);
  pairing_.expire(10.25 + kTimeout - 1e-6);
  EXPECT_EQ(answers_.size(), 1u) << "expired before the timeout";
  pairing_.expire(10.25 + kTimeout);
  ASSERT_EQ(answers_.size(), 2u);
  EXPECT_EQ(answers_[1].transition, 2);
  EXPECT_EQ(answers_[1].z, 0.5f);
  EXPECT_EQ(answers_[1].source, BeliefSource::LastBelief);
  EXPECT_EQ(pairing_.staleRun(), 1u);
  // Its belief comes after all: late, dropped, and not kept for a later transition.
  EXPECT_EQ(belief(2, 0.7f), Pairing::BeliefFate::Late);
  EXPECT_EQ(pairing_.lateBeliefs(), 1u);
  EXPECT_EQ(answers_.size(), 2u);
  // A fresh pairing ends the stale run.
  transition(3, 10.2);
  belief(3, 0.8f);
  EXPECT_EQ(answers_.back().source, BeliefSource::Own);
  EXPECT_EQ(pairing_.staleRun(), 0u);
}

TEST_F(BeliefPairingTest, TimeoutActsOnThePriorWithoutABeliefOfTheEpisode) {
  // No belief yet at all.
  transition(1, 10.0);
  pairing_.expire(11.0);
  ASSERT_EQ(answers_.size(), 1u);
  EXPECT_EQ(answers_[0].source, BeliefSource::Prior);
  EXPECT_EQ(answers_[0].z, -1.0f);
  // A belief of episode 1, then episode 2 starts: its reset marker and its first step
  // must not get episode 1's belief.
  transition(2, 11.0);
  belief(2, 0.5f);
  transition(3, 12.0, 2, true);
  transition(4, 12.05, 2);
  pairing_.expire(13.0);
  ASSERT_EQ(answers_.size(), 4u);
  EXPECT_EQ(answers_[2].transition, 3);
  EXPECT_EQ(answers_[2].source, BeliefSource::Prior);
  EXPECT_EQ(answers_[3].transition, 4);
  EXPECT_EQ(answers_[3].source, BeliefSource::Prior);
  EXPECT_EQ(pairing_.staleRun(), 2u);
  // Even with a belief of the same episode, a reset marker's context is empty: prior.
  belief(5, 0.9f, 3);
  transition(6, 14.0, 3, true);
  pairing_.expire(15.0);
  EXPECT_EQ(answers_.back().source, BeliefSource::Prior);
}

TEST_F(BeliefPairingTest, FinalTransitionsAreNotAnswered) {
  EXPECT_FALSE(transition(1, 10.0, 1, false, true));
  pairing_.expire(20.0);
  EXPECT_TRUE(answers_.empty());
  // A belief that came first for a final transition is dropped with it.
  EXPECT_EQ(belief(2, 0.5f), Pairing::BeliefFate::Early);
  EXPECT_FALSE(transition(2, 21.0, 1, false, true));
  EXPECT_TRUE(answers_.empty());
  // ... and is not taken by a transition of another stamp.
  transition(3, 22.0);
  EXPECT_TRUE(answers_.empty());
}

TEST_F(BeliefPairingTest, OutOfOrderStampsPairByStamp) {
  transition(1, 10.0);
  transition(2, 10.01);
  transition(3, 10.02);
  EXPECT_EQ(belief(3, 0.3f), Pairing::BeliefFate::Paired);
  EXPECT_EQ(belief(1, 0.1f), Pairing::BeliefFate::Paired);
  // And beliefs ahead of their transitions, in another order.
  EXPECT_EQ(belief(5, 0.5f), Pairing::BeliefFate::Early);
  EXPECT_EQ(belief(4, 0.4f), Pairing::BeliefFate::Early);
  transition(4, 10.03);
  transition(5, 10.04);
  EXPECT_EQ(belief(2, 0.2f), Pairing::BeliefFate::Paired);
  ASSERT_EQ(answers_.size(), 5u);
  const std::vector<std::pair<int, float>> expected = {
      {3, 0.3f}, {1, 0.1f}, {4, 0.4f}, {5, 0.5f}, {2, 0.2f}};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(answers_[i].transition, expected[i].first) << i;
    EXPECT_EQ(answers_[i].z, expected[i].second) << i;
    EXPECT_EQ(answers_[i].source, BeliefSource::Own) << i;
  }
  EXPECT_EQ(pairing_.pending(), 0u);
}

TEST_F(BeliefPairingTest, ExpireAnswersOldestFirstAndOnlyTheOverdue) {
  transition(1, 10.0);
  transition(2, 10.05);
  transition(3, 10.2);
  pairing_.expire(10.2);
  ASSERT_EQ(answers_.size(), 2u);
  EXPECT_EQ(answers_[0].transition, 1);
  EXPECT_EQ(answers_[1].transition, 2);
  ASSERT_TRUE(pairing_.nextDue());
  EXPECT_DOUBLE_EQ(*pairing_.nextDue(), 10.2 + kTimeout);
}

TEST_F(BeliefPairingTest, QueuesAreBounded) {
  // Beliefs stopped and nothing expires: the oldest waiting transition is answered on
  // the fallback rather than kept without end.
  const int n = static_cast<int>(Pairing::kMaxPending) + 5;
  for (int i = 1; i <= n; ++i) transition(i, 10.0);
  EXPECT_EQ(pairing_.pending(), Pairing::kMaxPending);
  ASSERT_EQ(answers_.size(), 5u);
  EXPECT_EQ(answers_[0].transition, 1);
  EXPECT_EQ(answers_[0].source, BeliefSource::Prior);
}

TEST_F(BeliefPairingTest, EarlyBeliefsAreBounded) {
  // Beliefs without transitions: only the newest are kept.
  const int n = static_cast<int>(Pairing::kMaxEarly) + 10;
  for (int i = 0; i < n; ++i) belief(1000 + i, 0.1f);
  transition(1000, 11.0);
  EXPECT_TRUE(answers_.empty()) << "the oldest early belief should have been dropped";
  transition(1000 + n - 1, 11.0);
  ASSERT_EQ(answers_.size(), 1u);
  EXPECT_EQ(answers_.back().transition, 1000 + n - 1);
  EXPECT_EQ(answers_.back().source, BeliefSource::Own);
}

TEST_F(BeliefPairingTest, APriorOfAnotherSizeDropsBeliefsItCannotUse) {
  belief(1, 0.5f);             // the last belief, size 1
  belief(2, 0.6f);             // early, size 1
  pairing_.setPrior(Eigen::VectorXf::Constant(2, -2.0f));
  transition(2, 10.0);         // its early belief is gone: waits
  EXPECT_TRUE(answers_.empty());
  pairing_.expire(11.0);
  ASSERT_EQ(answers_.size(), 1u);
  EXPECT_EQ(answers_[0].source, BeliefSource::Prior) << "a belief of the old size was used";
  EXPECT_EQ(answers_[0].z, -2.0f);
}

// A live reconfiguration of ~belief_timeout: waiting transitions are due by the new one.
TEST_F(BeliefPairingTest, ANewTimeoutAppliesToTransitionsAlreadyWaiting) {
  EXPECT_TRUE(transition(1, 10.0));
  pairing_.setBeliefTimeout(0.5);
  EXPECT_EQ(pairing_.beliefTimeout(), 0.5);
  ASSERT_TRUE(pairing_.nextDue());
  EXPECT_DOUBLE_EQ(*pairing_.nextDue(), 10.5);
  pairing_.expire(10.0 + kTimeout);
  EXPECT_TRUE(answers_.empty()) << "answered by the old timeout";
  pairing_.setBeliefTimeout(0.0625);
  pairing_.expire(10.0625);
  ASSERT_EQ(answers_.size(), 1u) << "the shorter timeout answers it at once";
  EXPECT_EQ(answers_[0].source, BeliefSource::Prior);
}

}  // namespace
