// belief_follows_task.test: the shipped non-stationary cheetah model (weights/) in the
// whole loop, in lockstep. Live goal-velocity changes by ~set_task, slow -> fast -> slow
// -> fast inside one episode: the belief z must settle at a distinct level for each
// goal, come back to the same level when the goal comes back, and cross the midpoint
// between the levels within a bounded number of ticks after each change. Nothing tells
// the encoder the task: it sees only transitions (s, a, r, s').
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "cemrl_ros/ResetEpisode.h"
#include "cemrl_ros/SetTask.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"

namespace {

using cemrl_ros::TaskBelief;
using cemrl_ros::Transition;

constexpr double kSlow = 0.5;  // m/s, the ends of the training range
constexpr double kFast = 3.0;
constexpr int kSegment = 250;  // ticks per goal (12.5 s of sim time): slowing down takes a while
constexpr int kPlateau = 50;   // last ticks of a segment that define its level
// The context holds T = 10 transitions. Slow -> fast is crossed at once (the reward
// drops). Fast -> slow can be slow: while the robot still runs faster than the new goal
// the belief need not sit between the two levels (one earlier shipped model's z left
// the goals' scale on the fast side until its policy had slowed down, docs/results.md),
// which took 0 to 64 ticks with earlier shipped models (0 with the one shipped now).
// Both are bounded, the second loosely (6 s of sim time).
constexpr int kMaxCrossTicksUp = 10;
constexpr int kMaxCrossTicksDown = 120;
constexpr double kPatience = 60.0;  // s, generous for a loaded CI machine

struct Tick {
  double goal = std::nan("");  // ground truth of the transition
  double z = std::nan("");     // belief for the transition with the same stamp
};

class Loop {
 public:
  explicit Loop(ros::NodeHandle nh) : nh_(nh) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh_.subscribe("transition", 10000, &Loop::onTransition, this, hints));
    subs_.push_back(nh_.subscribe("belief", 10000, &Loop::onBelief, this, hints));
  }

  // Ticks of `episode` by step, with both the transition and its belief.
  std::map<uint32_t, Tick> episode(uint32_t e) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<uint32_t, Tick> out;
    for (const auto& [stamp, t] : transitions_) {
      if (t->episode != e) continue;
      const auto b = beliefs_.find(stamp);
      if (b == beliefs_.end() || b->second->z.empty() || t->task.params.empty()) continue;
      out[t->step] = Tick{t->task.params[0], b->second->z[0]};
    }
    return out;
  }

  bool waitUntil(const std::function<bool()>& done, double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                        [&] { return !ros::ok() || done(); }) &&
           ros::ok();
  }
  // First step after `after` of episode e whose ground truth is `goal`.
  bool firstStepWithGoal(uint32_t e, double goal, uint32_t after, uint32_t& step) const {
    for (const auto& [stamp, t] : transitions_) {
      if (t->episode == e && t->step > after && !t->task.params.empty() &&
          t->task.params[0] == goal) {
        step = t->step;
        return true;
      }
    }
    return false;
  }
  // Step `step` of episode e and its belief are both here (beliefs come on their own
  // connection, so a transition can arrive before the belief of an earlier step).
  bool hasTick(uint32_t e, uint32_t step) const {
    for (const auto& [stamp, t] : transitions_) {
      if (t->episode == e && t->step == step) return beliefs_.count(stamp) > 0;
    }
    return false;
  }
  uint32_t lastStep(uint32_t e) const {
    uint32_t last = 0;
    for (const auto& [stamp, t] : transitions_) {
      if (t->episode == e) last = std::max(last, t->step);
    }
    return last;
  }
  bool hasBeliefs() const { return !beliefs_.empty(); }
  // The episode that a reset to `goal` started: the first reset marker with that goal in
  // an episode numbered `from` or later. The number the service returns can be passed
  // by an episode that ends on its own before the reset is applied.
  bool episodeStartedWithGoal(uint32_t from, double goal, uint32_t& episode) const {
    for (const auto& [stamp, t] : transitions_) {
      if (t->reset && t->episode >= from && !t->task.params.empty() &&
          t->task.params[0] == goal) {
        episode = t->episode;
        return true;
      }
    }
    return false;
  }

 private:
  void onTransition(const Transition::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    transitions_[m->header.stamp] = m;
    cv_.notify_all();
  }
  void onBelief(const TaskBelief::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    beliefs_[m->header.stamp] = m;
    cv_.notify_all();
  }

  ros::NodeHandle nh_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<ros::Time, Transition::ConstPtr> transitions_;
  std::map<ros::Time, TaskBelief::ConstPtr> beliefs_;
  // Last, so destroyed first: no callback runs into the members above once they go.
  std::vector<ros::Subscriber> subs_;
};

cemrl_ros::Task goal(double v) {
  cemrl_ros::Task task;
  task.name = "goal_velocity";
  task.params = {v};
  return task;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size()));
}

TEST(BeliefFollowsTask, ZSettlesPerGoalAndFollowsEachChange) {
  ros::NodeHandle nh;
  Loop loop(nh);
  ASSERT_TRUE(ros::service::waitForService("sim/reset_episode", ros::Duration(kPatience)));
  ASSERT_TRUE(ros::service::waitForService("sim/set_task", ros::Duration(kPatience)));
  ASSERT_TRUE(loop.waitUntil([&] { return loop.hasBeliefs(); }, kPatience))
      << "no belief: the inference node did not load the shipped checkpoint";

  cemrl_ros::ResetEpisode reset;
  reset.request.use_task = true;
  reset.request.task = goal(kSlow);
  ASSERT_TRUE(ros::service::call("sim/reset_episode", reset));
  ASSERT_TRUE(reset.response.success) << reset.response.message;
  uint32_t e = 0;
  ASSERT_TRUE(loop.waitUntil(
      [&] { return loop.episodeStartedWithGoal(reset.response.episode, kSlow, e); }, kPatience))
      << "no episode started with the goal of the reset";

  // Segment i starts at the first step whose ground truth carries its goal.
  const std::vector<double> goals = {kSlow, kFast, kSlow, kFast};
  std::vector<uint32_t> starts;
  for (size_t i = 0; i < goals.size(); ++i) {
    if (i > 0) {
      cemrl_ros::SetTask set;
      set.request.task = goal(goals[i]);
      ASSERT_TRUE(ros::service::call("sim/set_task", set));
      ASSERT_TRUE(set.response.success) << set.response.message;
    }
    uint32_t start = 0;
    ASSERT_TRUE(loop.waitUntil(
        [&] { return i == 0 || loop.firstStepWithGoal(e, goals[i], starts.back(), start); },
        kPatience))
        << "goal " << goals[i] << " never reached the ground truth";
    if (i == 0) start = 1;
    starts.push_back(start);
    ASSERT_TRUE(loop.waitUntil(
        [&] {
          return loop.lastStep(e) >= start + kSegment && loop.hasTick(e, start + kSegment - 1);
        },
        kPatience))
        << "the loop stopped in segment " << i;
  }

  const std::map<uint32_t, Tick> ticks = loop.episode(e);
  std::vector<double> level(goals.size()), spread(goals.size());
  for (size_t i = 0; i < goals.size(); ++i) {
    std::vector<double> z;
    for (uint32_t s = starts[i] + kSegment - kPlateau; s < starts[i] + kSegment; ++s) {
      const auto t = ticks.find(s);
      ASSERT_NE(t, ticks.end()) << "step " << s << " has no belief";
      EXPECT_EQ(t->second.goal, goals[i]) << "step " << s;
      z.push_back(t->second.z);
    }
    level[i] = mean(z);
    spread[i] = stddev(z);
    ROS_INFO("belief_follows_task: goal %.1f m/s from step %u: z %.3f +/- %.3f", goals[i],
             starts[i], level[i], spread[i]);
  }

  // Distinct levels, the same order each time, and a repeated goal back on its own side
  // of the midpoint (the level also depends a little on how fast the robot moves, which
  // the context carries over from the segment before).
  const double gap1 = level[1] - level[0];
  const double gap2 = level[3] - level[2];
  const double noise = *std::max_element(spread.begin(), spread.end());
  EXPECT_GT(std::abs(gap1), 4 * noise) << "slow and fast goals give overlapping beliefs";
  EXPECT_GT(gap1 * gap2, 0) << "the order of the levels flipped";
  EXPECT_LT(std::abs(level[2] - level[0]), 0.5 * std::abs(gap1)) << "slow level not repeated";
  EXPECT_LT(std::abs(level[3] - level[1]), 0.5 * std::abs(gap1)) << "fast level not repeated";

  // After each change, ticks until z is past the midpoint toward the new level.
  for (size_t i = 1; i < goals.size(); ++i) {
    const double mid = 0.5 * (level[i - 1] + level[i]);
    const double side = level[i] > level[i - 1] ? 1.0 : -1.0;
    int crossed = -1;
    for (int k = 0; k < kSegment; ++k) {
      const auto t = ticks.find(starts[i] + static_cast<uint32_t>(k));
      if (t != ticks.end() && side * (t->second.z - mid) > 0) {
        crossed = k;
        break;
      }
    }
    ROS_INFO("belief_follows_task: change %zu: midpoint crossed after %d ticks", i, crossed);
    EXPECT_GE(crossed, 0) << "change " << i << ": z never reached the new level";
    EXPECT_LE(crossed, goals[i] > goals[i - 1] ? kMaxCrossTicksUp : kMaxCrossTicksDown)
        << "change " << i;
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "belief_follows_task");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
