#pragma once

// The policy's pairing of transitions with the beliefs of the same stamp, without ROS
// (no ros headers: unit-tested on its own, test/unit/ros/test_belief_pairing.cpp).
//
// Transition and belief may arrive in either order. A transition is answered on its
// own belief as soon as both are in; one whose belief has not come within the timeout
// is answered anyway (expire), on the last belief of the same episode, or on the prior
// when there is none (a reset marker, whose context is empty so the prior is exactly
// what the encoder would say; or no belief yet this episode: one of another episode
// would be wrong). A belief that comes after such an answer is late and dropped; one
// that comes before its transition waits for it. Final transitions (done or truncated)
// are never answered: nothing follows them. All queues are bounded, so that a peer
// that goes quiet costs no memory.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <utility>

#include "cemrl/eigen_core.h"

namespace cemrl_ros {

// What the pairing needs to know of a transition.
struct PairingKey {
  uint64_t stamp = 0;    // header stamp, ns: the pairing key
  uint32_t episode = 0;
  bool reset = false;    // the episode's first transition (empty context)
  bool final = false;    // done or truncated: nothing follows, nothing to answer
};

enum class BeliefSource { Own, LastBelief, Prior };

// Payload: what the caller gets back with each answer (the transition message).
template <typename Payload>
class BeliefPairing {
 public:
  // Called for every answer: the transition, the z to act on, where it came from and
  // when the transition was received (s, the caller's clock; for latency).
  using Act = std::function<void(const Payload& transition, const Eigen::VectorXf& z,
                                 BeliefSource source, double received)>;
  enum class BeliefFate { Paired, Early, Late };

  // Bounds on the queues: a few ticks' worth is all lockstep or real time ever needs.
  static constexpr size_t kMaxPending = 64;
  static constexpr size_t kMaxEarly = 64;
  static constexpr size_t kMaxAnsweredWithout = 64;

  BeliefPairing(double belief_timeout, Act act)
      : timeout_(belief_timeout), act_(std::move(act)) {}

  // The z to act on when there is no belief (a new model's prior). Transitions in
  // flight stay: their beliefs are on the way. Beliefs of another size (a model with
  // another latent dimension) are dropped, as they cannot be acted on.
  void setPrior(const Eigen::VectorXf& prior) {
    prior_ = prior;
    if (have_last_ && last_z_.size() != prior.size()) have_last_ = false;
    early_.erase(std::remove_if(early_.begin(), early_.end(),
                                [&](const Early& b) { return b.z.size() != prior.size(); }),
                 early_.end());
  }

  // A transition, received at `received` (s). Returns false for a final one (not
  // answered).
  bool onTransition(const Payload& transition, const PairingKey& key, double received) {
    const auto early = std::find_if(early_.begin(), early_.end(),
                                    [&](const Early& b) { return b.stamp == key.stamp; });
    if (key.final) {
      if (early != early_.end()) early_.erase(early);
      return false;
    }
    if (early != early_.end()) {
      const Eigen::VectorXf z = std::move(early->z);
      early_.erase(early);
      answer(transition, z, BeliefSource::Own, received);
      return true;
    }
    if (pending_.size() >= kMaxPending) {
      // Only when beliefs stopped and expire() has not caught up.
      const Pending oldest = std::move(pending_.front());
      pending_.pop_front();
      fallback(oldest);
    }
    pending_.push_back({transition, key, received});
    return true;
  }

  // A belief of `stamp` in `episode`. It becomes the last belief of its episode either
  // way.
  BeliefFate onBelief(uint64_t stamp, uint32_t episode, const Eigen::VectorXf& z) {
    have_last_ = true;
    last_episode_ = episode;
    last_z_ = z;
    const auto pending = std::find_if(pending_.begin(), pending_.end(),
                                      [&](const Pending& p) { return p.key.stamp == stamp; });
    if (pending != pending_.end()) {
      const Pending p = std::move(*pending);
      pending_.erase(pending);
      answer(p.transition, z, BeliefSource::Own, p.received);
      return BeliefFate::Paired;
    }
    if (std::find(answered_without_.begin(), answered_without_.end(), stamp) !=
        answered_without_.end()) {
      ++late_;
      return BeliefFate::Late;
    }
    early_.push_back({stamp, z});
    while (early_.size() > kMaxEarly) early_.pop_front();
    return BeliefFate::Early;
  }

  // Answers, on a fallback, the transitions received `belief_timeout` or more before
  // `now`, oldest first.
  void expire(double now) {
    while (!pending_.empty() && now - pending_.front().received >= timeout_) {
      const Pending p = std::move(pending_.front());
      pending_.pop_front();
      fallback(p);
    }
  }

  // When the oldest waiting transition's belief is due (s), if one waits.
  std::optional<double> nextDue() const {
    if (pending_.empty()) return std::nullopt;
    return pending_.front().received + timeout_;
  }

  size_t pending() const { return pending_.size(); }
  uint64_t lateBeliefs() const { return late_; }
  // Answers in a row that were not on their own belief (0 after one that was).
  uint64_t staleRun() const { return stale_run_; }
  double beliefTimeout() const { return timeout_; }
  // A new timeout (a live reconfiguration): it applies to the transitions already
  // waiting too, so a shorter one answers those now overdue at the next expire().
  void setBeliefTimeout(double belief_timeout) { timeout_ = belief_timeout; }

 private:
  struct Pending {
    Payload transition;
    PairingKey key;
    double received = 0.0;
  };
  struct Early {
    uint64_t stamp = 0;
    Eigen::VectorXf z;
  };

  void fallback(const Pending& p) {
    answered_without_.push_back(p.key.stamp);
    while (answered_without_.size() > kMaxAnsweredWithout) answered_without_.pop_front();
    const bool last = !p.key.reset && have_last_ && last_episode_ == p.key.episode;
    answer(p.transition, last ? last_z_ : prior_,
           last ? BeliefSource::LastBelief : BeliefSource::Prior, p.received);
  }
  void answer(const Payload& t, const Eigen::VectorXf& z, BeliefSource source, double received) {
    stale_run_ = source == BeliefSource::Own ? 0 : stale_run_ + 1;
    act_(t, z, source, received);
  }

  double timeout_;
  Act act_;
  Eigen::VectorXf prior_;
  std::deque<Pending> pending_;
  std::deque<Early> early_;
  std::deque<uint64_t> answered_without_;
  bool have_last_ = false;
  uint32_t last_episode_ = 0;
  Eigen::VectorXf last_z_;
  uint64_t late_ = 0;
  uint64_t stale_run_ = 0;
};

}  // namespace cemrl_ros
