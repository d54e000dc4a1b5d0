// graph_faults.test: faults injected into the running loop (shipped model, lockstep):
//  - physics divergence (NaN forced into the state through the sim's test hook): the
//    episode ends flagged, the next one starts, inference and policy keep answering;
//  - the policy node killed and respawned: the sim times out and carries on with zeros,
//    the loop resumes within a bounded number of ticks and the sim's diagnostics count
//    the gap;
//  - the inference node killed and respawned: the policy acts on its last belief
//    meanwhile (counted in its diagnostics), beliefs resume with a refilling context.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "cemrl_ros/Action.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"

namespace {

using cemrl_ros::TaskBelief;
using cemrl_ros::Transition;
using diagnostic_msgs::DiagnosticStatus;

constexpr double kPatience = 30.0;  // s, for anything on a loaded CI machine
// graph_faults.test sets the sim's action timeout to 0.5 s, five times the policy's
// belief timeout, so that a policy on its fallback still answers in time while a
// respawn loads the CPU. A respawn (process start, ROS handshake, checkpoint load, about
// a second here) costs ~2 ticks of a dead policy, ~10 of a dead inference node. The
// bound leaves room for a loaded machine.
constexpr size_t kMaxGapTicks = 100;
constexpr size_t kTicksAfter = 50;  // ticks the loop must run normally after a fault
constexpr int kContext = 10;        // T of the shipped model

bool isZero(const std::vector<double>& a) {
  return std::all_of(a.begin(), a.end(), [](double x) { return x == 0.0; });
}

class Loop {
 public:
  explicit Loop(ros::NodeHandle nh) : nh_(nh) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh_.subscribe("transition", 100000, &Loop::onTransition, this, hints));
    subs_.push_back(nh_.subscribe("belief", 100000, &Loop::onBelief, this, hints));
    subs_.push_back(nh_.subscribe("/diagnostics", 100, &Loop::onDiagnostics, this));
  }

  bool waitUntil(const std::function<bool()>& done, double timeout = kPatience) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                        [&] { return !ros::ok() || done(); }) &&
           ros::ok();
  }
  // The caller holds the lock (inside waitUntil) or the loop is quiet.
  size_t transitions() const { return transitions_.size(); }
  const Transition& transition(size_t i) const { return *transitions_[i]; }
  const TaskBelief* belief(const ros::Time& stamp) const {
    const auto b = beliefs_.find(stamp);
    return b == beliefs_.end() ? nullptr : b->second.get();
  }
  // A counter of the latest diagnostics status of `task` (diagnostic_updater names
  // them "<node>: <task>"); -1 while none came.
  long long counter(const std::string& task, const std::string& key) const {
    const std::string suffix = ": " + task;
    for (const auto& [name, status] : diagnostics_) {
      if (name.size() < suffix.size() ||
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
        continue;
      }
      for (const auto& kv : status.values) {
        if (kv.key == key) return std::stoll(kv.value);
      }
    }
    return -1;
  }
  // Drops the statuses of `task`, so that the next counter() comes from a fresh message
  // (a restarted node's counters start again from zero).
  void forget(const std::string& task) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string suffix = ": " + task;
    for (auto it = diagnostics_.begin(); it != diagnostics_.end();) {
      const std::string& name = it->first;
      const bool match = name.size() >= suffix.size() &&
                         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
      it = match ? diagnostics_.erase(it) : std::next(it);
    }
  }
  std::unique_lock<std::mutex> lock() { return std::unique_lock<std::mutex>(mutex_); }

 private:
  void onTransition(const Transition::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    transitions_.push_back(m);
    cv_.notify_all();
  }
  void onBelief(const TaskBelief::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    beliefs_[m->header.stamp] = m;
    cv_.notify_all();
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : m->status) diagnostics_[s.name] = s;
    cv_.notify_all();
  }

  ros::NodeHandle nh_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Transition::ConstPtr> transitions_;
  std::map<ros::Time, TaskBelief::ConstPtr> beliefs_;
  std::map<std::string, DiagnosticStatus> diagnostics_;
  // Last, so destroyed first: no callback runs into the members above once they go.
  std::vector<ros::Subscriber> subs_;
};

// A normal tick: the policy answered (non-zero action) and the inference node believed.
bool answered(const Loop& loop, size_t i) {
  const Transition& t = loop.transition(i);
  return !t.reset && !isZero(t.action) && loop.belief(t.header.stamp) != nullptr;
}

class GraphFaults : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    loop_ = new Loop(ros::NodeHandle());
    ASSERT_TRUE(loop_->waitUntil([] {
      return loop_->transitions() > 20 && answered(*loop_, loop_->transitions() - 1);
    })) << "the loop never ran: inference or policy did not load the shipped checkpoint";
  }

  // Never deleted: the spinner threads deliver to it until ros::shutdown() in main.
  static Loop* loop_;
};
Loop* GraphFaults::loop_ = nullptr;

TEST_F(GraphFaults, DivergenceEndsTheEpisodeFlaggedAndTheLoopGoesOn) {
  ASSERT_TRUE(ros::service::waitForService("sim/inject_divergence", ros::Duration(kPatience)));
  size_t from = 0;
  {
    auto lock = loop_->lock();
    from = loop_->transitions();
  }
  std_srvs::Trigger inject;
  ASSERT_TRUE(ros::service::call("sim/inject_divergence", inject));
  ASSERT_TRUE(inject.response.success);

  size_t flagged = 0;
  ASSERT_TRUE(loop_->waitUntil([&] {
    for (size_t i = from; i < loop_->transitions(); ++i) {
      if (loop_->transition(i).diverged) {
        flagged = i;
        return true;
      }
    }
    return false;
  })) << "no transition was flagged diverged";
  // Beliefs come on their own connection: wait for the last checked tick's too.
  const size_t last = flagged + 1 + kTicksAfter;
  ASSERT_TRUE(loop_->waitUntil([&] {
    return loop_->transitions() > last + 5 && loop_->belief(loop_->transition(last).header.stamp);
  })) << "the loop stopped after the divergence";

  auto lock = loop_->lock();
  const Transition& bad = loop_->transition(flagged);
  EXPECT_TRUE(bad.truncated);
  EXPECT_FALSE(bad.done);
  for (double x : bad.next_state) EXPECT_TRUE(std::isfinite(x)) << "a non-finite state went out";
  const Transition& next = loop_->transition(flagged + 1);
  EXPECT_TRUE(next.reset) << "the next transition does not start an episode";
  EXPECT_EQ(next.episode, bad.episode + 1);
  // Downstream did not crash and keeps answering: every later tick normal, every belief
  // finite.
  for (size_t i = flagged + 2; i <= last; ++i) {
    EXPECT_TRUE(answered(*loop_, i)) << "tick " << i - flagged << " after the divergence";
    const TaskBelief* b = loop_->belief(loop_->transition(i).header.stamp);
    if (!b) continue;
    for (double z : b->z) EXPECT_TRUE(std::isfinite(z));
  }
  lock.unlock();
  ASSERT_TRUE(loop_->waitUntil(
      [] { return loop_->counter("simulation", "diverged episodes") >= 1; }))
      << "the sim's diagnostics do not count the diverged episode";
}

// Kills `node` (as an operator or a crash would; roslaunch respawns it) and waits until
// the loop has been `normal` for kTicksAfter ticks in a row after a gap of abnormal
// ticks. gap = [first, resumed) in transition indices.
struct Gap {
  size_t first = 0, resumed = 0;
  size_t ticks() const { return resumed - first; }
  // Ticks of the gap for which `pred` holds. A counter is compared with this, not with
  // ticks(): an episode boundary in the gap adds a reset marker (no wait, no timeout)
  // and a final transition (no answer, no fallback).
  size_t count(Loop& loop, const std::function<bool(const Transition&)>& pred) const {
    auto lock = loop.lock();
    size_t n = 0;
    for (size_t i = first; i < resumed; ++i) n += pred(loop.transition(i)) ? 1 : 0;
    return n;
  }
};
bool killAndMeasure(Loop& loop, const std::string& node,
                    const std::function<bool(size_t)>& normal, Gap& gap) {
  size_t killed_at = 0;
  {
    auto lock = loop.lock();
    killed_at = loop.transitions();
  }
  const std::string command = "rosnode kill " + node + " > /dev/null 2>&1";
  if (std::system(command.c_str()) != 0) {
    ADD_FAILURE() << command << " failed";
    return false;
  }
  return loop.waitUntil([&] {
    gap = Gap{};
    size_t run = 0;
    for (size_t i = killed_at; i < loop.transitions(); ++i) {
      if (loop.transition(i).reset) continue;
      if (!normal(i)) {
        if (gap.first == 0) gap.first = i;
        run = 0;
      } else if (gap.first != 0) {
        if (run++ == 0) gap.resumed = i;
        if (run >= kTicksAfter) return true;
      }
    }
    return false;
  });
}

TEST_F(GraphFaults, PolicyRestartResumesTheLoopAndTheSimCountsTheGap) {
  long long timeouts_before = -1;
  loop_->forget("simulation");
  ASSERT_TRUE(loop_->waitUntil([&] {
    timeouts_before = loop_->counter("simulation", "missing actions (timeout / stale)");
    return timeouts_before >= 0;
  })) << "no sim diagnostics";
  // The sim's answer to a silent policy is zeros.
  Gap gap;
  ASSERT_TRUE(killAndMeasure(
      *loop_, "/policy", [](size_t i) { return !isZero(loop_->transition(i).action); }, gap))
      << "the restarted policy did not come back into the loop";
  ROS_INFO("graph_faults: policy restart: %zu ticks without actions", gap.ticks());
  EXPECT_LE(gap.ticks(), kMaxGapTicks);
  // The diagnostics show the gap: one timeout per tick without an action.
  const auto timeouts = static_cast<long long>(
      gap.count(*loop_, [](const Transition& t) { return !t.reset && isZero(t.action); }));
  ASSERT_TRUE(loop_->waitUntil([&] {
    return loop_->counter("simulation", "missing actions (timeout / stale)") >=
           timeouts_before + timeouts;
  })) << "the sim's missing-actions counter does not show the " << timeouts
      << " ticks without an action";
}

TEST_F(GraphFaults, InferenceRestartKeepsThePolicyActingAndBeliefsResume) {
  // Actions without a fresh belief: on the last one, or on the prior after a reset
  // marker in the gap (a belief from another episode would be wrong).
  const auto fallbacks = [] {
    const long long last = loop_->counter("policy", "actions on the last belief (stale or missing)");
    const long long prior = loop_->counter("policy", "actions on the prior (no belief)");
    return last < 0 || prior < 0 ? -1 : last + prior;
  };
  long long before = -1;
  loop_->forget("policy");
  ASSERT_TRUE(loop_->waitUntil([&] {
    before = fallbacks();
    return before >= 0;
  })) << "no policy diagnostics";
  Gap gap;
  ASSERT_TRUE(killAndMeasure(
      *loop_, "/inference",
      [](size_t i) { return loop_->belief(loop_->transition(i).header.stamp) != nullptr; }, gap))
      << "beliefs did not come back after the inference node was restarted";
  ROS_INFO("graph_faults: inference restart: %zu ticks without beliefs", gap.ticks());
  EXPECT_LE(gap.ticks(), kMaxGapTicks);

  auto lock = loop_->lock();
  // Meanwhile the policy answered every tick on its last belief: no zeros.
  for (size_t i = gap.first; i < gap.resumed; ++i) {
    const Transition& t = loop_->transition(i);
    if (!t.reset) {
      EXPECT_FALSE(isZero(t.action)) << "tick " << i - gap.first << " of the gap";
    }
  }
  // The restarted node starts from an empty window, which refills to T.
  const TaskBelief* first = loop_->belief(loop_->transition(gap.resumed).header.stamp);
  ASSERT_NE(first, nullptr);
  EXPECT_LT(first->context_length, static_cast<uint32_t>(kContext));
  bool refilled = false;
  for (size_t i = gap.resumed; i < gap.resumed + kTicksAfter; ++i) {
    const TaskBelief* b = loop_->belief(loop_->transition(i).header.stamp);
    refilled = refilled || (b && b->context_length == static_cast<uint32_t>(kContext));
  }
  EXPECT_TRUE(refilled) << "the context never refilled to " << kContext;
  lock.unlock();
  // The policy answers every tick but an episode's last one.
  const auto answered_in_gap = static_cast<long long>(
      gap.count(*loop_, [](const Transition& t) { return !t.done && !t.truncated; }));
  ASSERT_TRUE(loop_->waitUntil([&] { return fallbacks() >= before + answered_in_gap; }))
      << "the policy's diagnostics do not count the actions taken without a fresh belief: "
      << fallbacks() << " now, " << before << " before the " << answered_in_gap
      << " answered ticks of the gap";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "graph_faults");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
