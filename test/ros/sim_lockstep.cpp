// Rostest of sim_node in lockstep mode (sim_lockstep.test). This node is the policy: it
// answers the sim's transitions itself, or holds an answer back, and checks what the
// sim does with each answer, with its services and with bad input.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>

#include "cemrl_ros/Action.h"
#include "cemrl_ros/ResetEpisode.h"
#include "cemrl_ros/SetTask.h"
#include "cemrl_ros/Transition.h"

namespace {

using cemrl_ros::Action;
using cemrl_ros::Transition;
using Actions = std::vector<double>;

constexpr size_t kStateDim = 19;   // half-cheetah observation without torso x (the config)
constexpr size_t kActionDim = 6;   // half-cheetah actuators
constexpr double kDt = 0.05;       // frame_skip 5 x MuJoCo timestep 0.01 s
// How long anything the sim does promptly may take on a loaded machine.
constexpr double kPatience = 3.0;
constexpr size_t kNone = std::numeric_limits<size_t>::max();

const Actions kCruise = {0.2, -0.2, 0.1, -0.1, 0.3, -0.3};
const Actions kProbe = {0.4, 0.3, 0.2, -0.2, -0.3, -0.4};
const Actions kZeros(kActionDim, 0.0);

struct Received {
  Transition::ConstPtr msg;  // null: nothing arrived in time
  ros::WallTime at;          // when this node got it
};

std::string describe(const Transition& t) {
  std::ostringstream out;
  out << "episode " << t.episode << " step " << t.step << (t.reset ? " (reset)" : "")
      << (t.truncated ? " (truncated)" : "") << " stamp " << t.header.stamp;
  return out.str();
}

bool isFinal(const Transition& t) { return t.done || t.truncated; }

int g_episode_length = 0;  // the sim's env/episode_length

// The policy side of the sim: logs every transition, in arrival (= publishing) order,
// and answers it at once (auto) or leaves the answer to the test (manual).
class Policy {
 public:
  explicit Policy(ros::NodeHandle nh) : nh_(nh) {
    action_pub_ = nh_.advertise<Action>("action", 10);
    transition_sub_ = nh_.subscribe("transition", 1000, &Policy::onTransition, this,
                                    ros::TransportHints().tcpNoDelay());
  }

  // Waits for the sim's services and for both topic connections, then opens
  // persistent service clients (so that a call is one round trip, well inside the
  // action timeout).
  bool connect(double timeout) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    for (const char* name : {"sim/set_task", "sim/reset_episode", "sim/pause"}) {
      const double left = (deadline - ros::WallTime::now()).toSec();
      if (left <= 0 || !ros::service::waitForService(name, ros::Duration(left))) return false;
    }
    while (action_pub_.getNumSubscribers() == 0 || transition_sub_.getNumPublishers() == 0) {
      if (ros::WallTime::now() > deadline || !ros::ok()) return false;
      ros::WallDuration(0.01).sleep();  // no event for a new connection: poll
    }
    set_task_ = nh_.serviceClient<cemrl_ros::SetTask>("sim/set_task", true);
    reset_ = nh_.serviceClient<cemrl_ros::ResetEpisode>("sim/reset_episode", true);
    pause_ = nh_.serviceClient<std_srvs::SetBool>("sim/pause", true);
    connected_ = true;
    return true;
  }
  bool connected() const { return connected_; }

  void setAuto(bool on, const Actions& action = kCruise) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto_answer_ = on;
    auto_action_ = action;
  }

  size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_.size();
  }

  // Transition number i since this node started, waiting up to `timeout` for it.
  Received at(size_t i, double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                 [&] { return log_.size() > i || !ros::ok(); });
    return i < log_.size() ? log_[i] : Received{};
  }

  // Waits until `done(log)` holds; false on timeout.
  bool waitUntil(const std::function<bool(const std::vector<Received>&)>& done,
                 double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                        [&] { return done(log_); });
  }

  std::vector<Received> log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }

  // Switches to manual answers and returns the index of the next transition the sim
  // waits on (not an episode's last one, which nothing waits for), fresh: the whole
  // action timeout is still ahead. kNone if none comes. The held transition leaves room
  // for `steps` answered steps before the episode ends, so that a test that answers it
  // and then the transition after it does not run into a reset; transitions skipped for
  // that are answered at once with the cruise action.
  size_t hold(double action_timeout, int steps = 1) {
    setAuto(false);
    for (size_t i = size();; ++i) {
      const Received r = at(i, action_timeout + kPatience);
      if (!r.msg) return kNone;
      if (isFinal(*r.msg)) continue;
      if (static_cast<int>(r.msg->step) + steps <= g_episode_length) return i;
      answer(*r.msg, kCruise);
    }
  }

  void answer(const Transition& t, const Actions& action) {
    answer(t, action, t.header.stamp);
  }
  void answer(const Transition& t, const Actions& action, const ros::Time& stamp) {
    Action out;
    out.header = t.header;
    out.header.stamp = stamp;
    out.episode = t.episode;
    out.step = t.step;
    out.action = action;
    action_pub_.publish(out);
  }

  ros::ServiceClient& setTask() { return set_task_; }
  ros::ServiceClient& reset() { return reset_; }
  ros::ServiceClient& pause() { return pause_; }

 private:
  void onTransition(const Transition::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    log_.push_back({msg, ros::WallTime::now()});
    // Like the gait node: nothing waits for the answer to an episode's last step.
    if (auto_answer_ && !isFinal(*msg)) answer(*msg, auto_action_);
    cv_.notify_all();
  }

  ros::NodeHandle nh_;
  ros::Publisher action_pub_;
  ros::Subscriber transition_sub_;
  ros::ServiceClient set_task_, reset_, pause_;
  bool connected_ = false;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Received> log_;
  bool auto_answer_ = true;
  Actions auto_action_ = kCruise;
};

Policy* g_policy = nullptr;
double g_action_timeout = 0.0;

// What every single transition must look like.
testing::AssertionResult wellFormed(const Transition& t) {
  auto fail = [&] { return testing::AssertionFailure() << describe(t) << ": "; };
  if (t.state.size() != kStateDim || t.next_state.size() != kStateDim) {
    return fail() << "state sizes " << t.state.size() << "/" << t.next_state.size();
  }
  if (t.action.size() != kActionDim) return fail() << "action size " << t.action.size();
  if (t.done || t.diverged) return fail() << "done or diverged";
  if (static_cast<int>(t.step) > g_episode_length) return fail() << "step past the end";
  if (t.truncated != (static_cast<int>(t.step) == g_episode_length)) {
    return fail() << "truncated must be set exactly on step " << g_episode_length;
  }
  if (t.reset) {
    if (t.step != 0) return fail() << "reset marker with a step count";
    if (t.action != kZeros) return fail() << "reset marker with an action";
    if (t.state != t.next_state) return fail() << "reset marker: state != next_state";
  } else if (t.step == 0) {
    return fail() << "step 0 without the reset flag";
  }
  if (t.task.name != "goal_velocity" || t.task.params.size() != 1) {
    return fail() << "task " << t.task.name;
  }
  if (t.header.frame_id != "world") return fail() << "frame " << t.header.frame_id;
  return testing::AssertionSuccess();
}

// What must hold between two consecutive transitions, resets included.
testing::AssertionResult consecutive(const Transition& prev, const Transition& cur) {
  auto fail = [&] {
    return testing::AssertionFailure() << describe(prev) << " -> " << describe(cur) << ": ";
  };
  if (!(cur.header.stamp > prev.header.stamp)) return fail() << "stamp not increasing";
  // Simulated time moves by one step per transition, the reset included, and not at all
  // while the sim waits or is paused.
  const double dt = (cur.header.stamp - prev.header.stamp).toSec();
  if (std::abs(dt - kDt) > 1e-6) return fail() << "stamps " << dt << " s apart";
  if (isFinal(prev) && !cur.reset) return fail() << "no reset after the episode's end";
  if (cur.reset) {
    if (cur.episode != prev.episode + 1) return fail() << "episode not counted up";
  } else {
    if (cur.episode != prev.episode) return fail() << "episode changed without reset";
    if (cur.step != prev.step + 1) return fail() << "step not counted up";
    if (cur.state != prev.next_state) return fail() << "state != previous next_state";
  }
  return testing::AssertionSuccess();
}

testing::AssertionResult sequence(const std::vector<Received>& log, size_t from, size_t to) {
  for (size_t i = from; i < to && i < log.size(); ++i) {
    testing::AssertionResult ok = wellFormed(*log[i].msg);
    if (ok && i > from) ok = consecutive(*log[i - 1].msg, *log[i].msg);
    if (!ok) return ok << " (transition " << i << ")";
  }
  return testing::AssertionSuccess();
}

class SimLockstep : public testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(g_policy && g_policy->connected()) << "no connection to the sim";
    policy().setAuto(true);
  }
  void TearDown() override {
    // Leave the sim running for the next test, whatever this one did.
    std_srvs::SetBool run;
    run.request.data = false;
    policy().pause().call(run);
    policy().setAuto(true);
  }
  Policy& policy() { return *g_policy; }

  // Answers held transition i with `action` and returns the next transition. The sim
  // must step with that very action (clipped to [-1, 1] as `applied`).
  Received stepHeld(size_t i, const Actions& action, const Actions& applied) {
    const Received held = policy().at(i, 0);
    policy().answer(*held.msg, action);
    const Received next = policy().at(i + 1, kPatience);
    if (!next.msg) {
      ADD_FAILURE() << "no transition after answering " << describe(*held.msg);
    } else {
      EXPECT_FALSE(next.msg->reset) << describe(*next.msg);
      EXPECT_EQ(next.msg->step, held.msg->step + 1) << describe(*next.msg);
      EXPECT_EQ(next.msg->action, applied)
          << "the step after " << describe(*held.msg)
          << " did not apply the answer (zeros: the sim timed out first)";
    }
    return next;
  }
  Received stepHeld(size_t i, const Actions& action) { return stepHeld(i, action, action); }

  // Holds the next transition, leaves it unanswered (or answered only by `answers`,
  // which the sim must ignore) and checks that the sim waits out its timeout and then
  // steps with zeros.
  void expectTimeout(const std::function<void(const Transition&)>& answers) {
    // Make the current action non-zero first, so that zeros can only mean timeout.
    // An episode's last step is not waited on: that one would tell nothing.
    const size_t i = policy().hold(g_action_timeout, 2);
    ASSERT_NE(i, kNone) << "no transition";
    const Received first = stepHeld(i, kProbe);
    ASSERT_TRUE(first.msg);
    ASSERT_FALSE(isFinal(*first.msg));
    answers(*first.msg);
    const Received next = policy().at(i + 2, g_action_timeout + kPatience);
    ASSERT_TRUE(next.msg) << "the sim stopped after " << describe(*first.msg);
    EXPECT_EQ(next.msg->action, kZeros) << "an ignored or missing answer must give zeros";
    EXPECT_EQ(next.msg->step, first.msg->step + 1);
    // Timestamps on this side: the next one arrives a timeout later, less jitter.
    EXPECT_GE((next.at - first.at).toSec(), 0.5 * g_action_timeout)
        << "the sim did not wait for the answer";
  }

  // index -1: a commanded task; >= 0 with no params: a task of the sim's task set.
  cemrl_ros::SetTask::Response setTask(const std::string& name, const Actions& params,
                                       int index = -1, bool out_of_range_ok = false) {
    cemrl_ros::SetTask srv;
    srv.request.task.name = name;
    srv.request.task.index = index;
    srv.request.task.params = params;
    srv.request.out_of_range_ok = out_of_range_ok;
    EXPECT_TRUE(policy().setTask().call(srv)) << "set_task call failed";
    return srv.response;
  }

  // Holds a transition and pauses the sim, so that calls may take longer than the
  // action timeout (a task set before the hold could be used up by an episode's last
  // step, and the next episode would draw its own). Returns the held index.
  size_t holdPaused() {
    const size_t i = policy().hold(g_action_timeout, 2);
    if (i == kNone) return kNone;
    std_srvs::SetBool pause;
    pause.request.data = true;
    if (!policy().pause().call(pause)) return kNone;
    return i;
  }
  bool unpause() {
    std_srvs::SetBool pause;
    pause.request.data = false;
    return policy().pause().call(pause);
  }
};

// Runs through a whole episode and into the next one with prompt answers.
TEST_F(SimLockstep, CountsStepsAndEpisodes) {
  const size_t from = policy().size();
  size_t first_reset = kNone, second_reset = kNone;
  // Two reset markers after `from` and a few steps after the second.
  const bool done = policy().waitUntil(
      [&](const std::vector<Received>& log) {
        first_reset = second_reset = kNone;
        for (size_t i = from; i < log.size(); ++i) {
          if (!log[i].msg->reset) continue;
          if (first_reset == kNone) {
            first_reset = i;
          } else {
            second_reset = i;
            break;
          }
        }
        return second_reset != kNone && log.size() > second_reset + 3;
      },
      // Prompt steps take milliseconds; this even allows for a timeout on each.
      kPatience + 2 * g_episode_length * g_action_timeout);
  ASSERT_TRUE(done) << "no two episode starts within the time; got " << policy().size() - from;

  const std::vector<Received> log = policy().log();
  ASSERT_TRUE(sequence(log, from, second_reset + 4));
  // A whole episode between the markers: steps 0 .. episode_length, the last truncated,
  // each applying the answer to the one before.
  ASSERT_EQ(second_reset - first_reset, static_cast<size_t>(g_episode_length) + 1);
  const Transition& start = *log[first_reset].msg;
  size_t task_changes = 0;
  for (size_t i = first_reset; i < second_reset; ++i) {
    const Transition& t = *log[i].msg;
    EXPECT_EQ(t.episode, start.episode);
    EXPECT_EQ(static_cast<int>(t.step), static_cast<int>(i - first_reset));
    EXPECT_EQ(t.truncated, i + 1 == second_reset) << describe(t);
    if (i > first_reset) {
      EXPECT_EQ(t.action, kCruise) << describe(t);
    }
    if (!(t.task == start.task)) ++task_changes;
  }
  EXPECT_EQ(task_changes, 0u) << "trigger 'command': the task must not change by itself";
  const Transition& next_start = *log[second_reset].msg;
  EXPECT_EQ(next_start.episode, start.episode + 1);
  EXPECT_TRUE(next_start.reset);
  EXPECT_EQ(next_start.step, 0u);
  EXPECT_EQ(log[second_reset + 1].msg->step, 1u);
  EXPECT_EQ(log[second_reset + 1].msg->action, kCruise);
}

// No step happens before the answer, even one that comes late.
TEST_F(SimLockstep, WaitsForTheAnswer) {
  for (int round = 0; round < 3; ++round) {
    const size_t i = policy().hold(g_action_timeout);
    ASSERT_NE(i, kNone) << "no transition";
    const Received early = policy().at(i + 1, 0.1);  // well inside the action timeout
    ASSERT_FALSE(early.msg) << "stepped without an answer: " << describe(*early.msg);
    const Received next = stepHeld(i, kProbe);
    ASSERT_TRUE(next.msg);
    EXPECT_EQ(next.msg->state, policy().at(i, 0).msg->next_state);
  }
}

TEST_F(SimLockstep, TimesOutWithZeroAction) {
  ASSERT_NO_FATAL_FAILURE(expectTimeout([](const Transition&) {}));
  // And it carries on with answers as before.
  const size_t i = policy().hold(g_action_timeout);
  ASSERT_NE(i, kNone);
  EXPECT_TRUE(stepHeld(i, kCruise).msg);
}

TEST_F(SimLockstep, SetTaskAppliesFromTheNextTransition) {
  const size_t i = policy().hold(g_action_timeout, 2);
  ASSERT_NE(i, kNone) << "no transition";
  const Transition held = *policy().at(i, 0).msg;
  ASSERT_NE(held.task.params, Actions{2.5}) << "test needs another task to start with";

  const cemrl_ros::SetTask::Response res = setTask("goal_velocity", {2.5});
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_FALSE(res.message.empty());
  // The call returned before the answer went out, so the step that applies the answer
  // is the first one after the change.
  const Received next = stepHeld(i, kProbe);
  ASSERT_TRUE(next.msg);
  EXPECT_EQ(next.msg->task.name, "goal_velocity");
  EXPECT_EQ(next.msg->task.params, Actions{2.5});
  EXPECT_EQ(next.msg->task.index, -1) << "a commanded task has no task-set index";
  // Trigger 'command': it stays.
  const Received after = stepHeld(i + 1, kCruise);
  ASSERT_TRUE(after.msg);
  EXPECT_EQ(after.msg->task.params, Actions{2.5});
}

TEST_F(SimLockstep, SetTaskRefusesInvalidTasks) {
  // All calls while the sim waits on a held transition, paused so that they may take
  // longer than the action timeout: a task set before the hold could be used up by an
  // episode's last step, and the next episode would draw its own.
  const size_t i = policy().hold(g_action_timeout);
  ASSERT_NE(i, kNone);
  std_srvs::SetBool pause;
  pause.request.data = true;
  ASSERT_TRUE(policy().pause().call(pause));
  // An empty name keeps the environment's family.
  cemrl_ros::SetTask::Response res = setTask("", {1.75});
  EXPECT_TRUE(res.success) << res.message;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::string, Actions>> invalid = {
      {"goal_speed", {1.0}},        // unknown family
      {"goal_velocity", {nan}},     // not finite
      {"goal_velocity", {inf}},
      {"goal_velocity", {}},        // wrong parameter count
      {"goal_velocity", {1.0, 2.0}},
      {"goal_direction", {0.3}},    // a direction is +1 or -1
      {"goal_direction", {1.0}},    // valid, but not this environment's family
  };
  for (const auto& [name, params] : invalid) {
    res = setTask(name, params);
    EXPECT_FALSE(res.success) << name << " [" << params.size() << " params] was accepted";
    EXPECT_FALSE(res.message.empty()) << name << ": refusal without a reason";
  }
  pause.request.data = false;
  ASSERT_TRUE(policy().pause().call(pause));
  // None of them replaced the valid task.
  const Received next = stepHeld(i, kCruise);
  ASSERT_TRUE(next.msg);
  EXPECT_EQ(next.msg->task.name, "goal_velocity");
  EXPECT_EQ(next.msg->task.params, Actions{1.75});
  EXPECT_EQ(next.msg->task.index, -1);
}

// The sim's config trains on goal velocities 0.5 to 3 m/s (test split: 30 tasks). A
// goal outside that range is refused with the range in the message unless the request
// says it is meant; task indices refer to the task set and must exist.
TEST_F(SimLockstep, SetTaskChecksTheTrainedRangeAndTaskIndex) {
  const size_t i = holdPaused();
  ASSERT_NE(i, kNone);
  for (const double goal : {1e9, 3.01, 0.2, -1.0}) {
    const cemrl_ros::SetTask::Response res = setTask("goal_velocity", {goal});
    EXPECT_FALSE(res.success) << goal << " m/s was accepted: " << res.message;
    EXPECT_NE(res.message.find("0.5 to 3 m/s"), std::string::npos)
        << "the refusal must state the trained range: " << res.message;
    EXPECT_NE(res.message.find("out_of_range_ok"), std::string::npos) << res.message;
  }
  cemrl_ros::SetTask::Response res = setTask("goal_velocity", {3.0});
  EXPECT_TRUE(res.success) << "the range's end is inside it: " << res.message;
  for (const int index : {999999, 30, -2}) {
    res = setTask("", {}, index);
    EXPECT_FALSE(res.success) << "task index " << index << " was accepted: " << res.message;
    EXPECT_FALSE(res.message.empty());
  }
  EXPECT_NE(setTask("", {}, 999999).message.find("30 tasks"), std::string::npos);
  res = setTask("goal_velocity", {1.0}, 7);
  EXPECT_FALSE(res.success) << "an index and params in one request: " << res.message;
  res = setTask("goal_direction", {}, 3);
  EXPECT_FALSE(res.success) << "task 3 is a goal velocity: " << res.message;

  // Meant: a goal outside the range, with the flag; the reply says it is outside.
  res = setTask("goal_velocity", {4.5}, -1, true);
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_NE(res.message.find("outside the trained range"), std::string::npos) << res.message;
  ASSERT_TRUE(unpause());
  Received next = stepHeld(i, kCruise);
  ASSERT_TRUE(next.msg);
  EXPECT_EQ(next.msg->task.params, Actions{4.5});
  EXPECT_EQ(next.msg->task.index, -1);

  // A task of the set by index: its own parameter and index.
  const size_t j = holdPaused();
  ASSERT_NE(j, kNone);
  res = setTask("", {}, 3);
  EXPECT_TRUE(res.success) << res.message;
  ASSERT_TRUE(unpause());
  next = stepHeld(j, kCruise);
  ASSERT_TRUE(next.msg);
  EXPECT_EQ(next.msg->task.name, "goal_velocity");
  EXPECT_EQ(next.msg->task.index, 3);
  ASSERT_EQ(next.msg->task.params.size(), 1u);
  EXPECT_GE(next.msg->task.params[0], 0.5);
  EXPECT_LE(next.msg->task.params[0], 3.0);
}

TEST_F(SimLockstep, ResetEpisodeChecksTheTrainedRangeAndTaskIndex) {
  const size_t i = policy().hold(g_action_timeout, 2);
  ASSERT_NE(i, kNone);
  const Transition held = *policy().at(i, 0).msg;
  cemrl_ros::ResetEpisode srv;
  srv.request.use_task = true;
  srv.request.task.name = "goal_velocity";
  srv.request.task.index = -1;
  srv.request.task.params = {1e9};
  ASSERT_TRUE(policy().reset().call(srv));
  EXPECT_FALSE(srv.response.success) << srv.response.message;
  EXPECT_NE(srv.response.message.find("0.5 to 3 m/s"), std::string::npos) << srv.response.message;
  srv.request.task.params = {};
  srv.request.task.index = 999999;
  ASSERT_TRUE(policy().reset().call(srv));
  EXPECT_FALSE(srv.response.success) << srv.response.message;
  EXPECT_NE(srv.response.message.find("does not exist"), std::string::npos) << srv.response.message;
  // Neither started an episode.
  Received on = stepHeld(i, kCruise);
  ASSERT_TRUE(on.msg);
  EXPECT_EQ(on.msg->episode, held.episode) << "a refused reset started an episode";
  EXPECT_FALSE(on.msg->reset);

  // With the flag the reset goes through and the episode runs on the goal.
  srv.request.task.index = -1;
  srv.request.task.params = {3.5};
  srv.request.out_of_range_ok = true;
  ASSERT_TRUE(policy().reset().call(srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  const Received start = policy().at(i + 2, kPatience);
  ASSERT_TRUE(start.msg) << "no new episode";
  EXPECT_TRUE(start.msg->reset) << describe(*start.msg);
  EXPECT_EQ(start.msg->episode, srv.response.episode);
  EXPECT_EQ(start.msg->task.params, Actions{3.5});
}

TEST_F(SimLockstep, ResetEpisodeStartsAnEpisodeWithTheTask) {
  const size_t i = policy().hold(g_action_timeout);
  ASSERT_NE(i, kNone) << "no transition";
  const Transition held = *policy().at(i, 0).msg;

  cemrl_ros::ResetEpisode srv;
  srv.request.use_task = true;
  srv.request.task.name = "goal_velocity";
  srv.request.task.params = {1.25};
  ASSERT_TRUE(policy().reset().call(srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  EXPECT_FALSE(srv.response.message.empty());
  EXPECT_EQ(srv.response.episode, held.episode + 1);

  // The episode in progress is dropped at once: no answer needed.
  const Received start = policy().at(i + 1, kPatience);
  ASSERT_TRUE(start.msg) << "no new episode";
  EXPECT_TRUE(start.msg->reset) << describe(*start.msg);
  EXPECT_EQ(start.msg->step, 0u);
  EXPECT_EQ(start.msg->episode, srv.response.episode);
  EXPECT_EQ(start.msg->task.params, Actions{1.25});
  EXPECT_EQ(start.msg->task.index, -1);
  EXPECT_TRUE(consecutive(held, *start.msg));
  const Received first = stepHeld(i + 1, kCruise);
  ASSERT_TRUE(first.msg);
  EXPECT_EQ(first.msg->episode, srv.response.episode);
  EXPECT_EQ(first.msg->task.params, Actions{1.25});
  EXPECT_EQ(first.msg->state, start.msg->next_state);

  // Without a task, one is drawn from the task set.
  srv.request.use_task = false;
  srv.request.task = cemrl_ros::Task();
  ASSERT_TRUE(policy().reset().call(srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  const Received drawn = policy().at(i + 3, kPatience);
  ASSERT_TRUE(drawn.msg) << "no new episode";
  EXPECT_TRUE(drawn.msg->reset) << describe(*drawn.msg);
  EXPECT_EQ(drawn.msg->episode, srv.response.episode);
  EXPECT_GE(drawn.msg->task.index, 0) << "a drawn task has its task-set index";

  // Invalid tasks are refused up front and the episode goes on. Index -1: commanded
  // tasks (params empty with an index >= 0 would name a task of the set).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& params : {Actions{nan}, Actions{}}) {
    srv.request.use_task = true;
    srv.request.task.name = "goal_velocity";
    srv.request.task.index = -1;
    srv.request.task.params = params;
    ASSERT_TRUE(policy().reset().call(srv));
    EXPECT_FALSE(srv.response.success);
    EXPECT_FALSE(srv.response.message.empty());
  }
  const Received on = stepHeld(i + 3, kCruise);
  ASSERT_TRUE(on.msg);
  EXPECT_EQ(on.msg->episode, drawn.msg->episode) << "a refused reset started an episode";
}

// onReset must check that the family fits the environment, not only the parameters:
// a wrong-family task once made the node accept the reset and then die in
// Environment::reset.
TEST_F(SimLockstep, ResetEpisodeRefusesTaskOfAnotherFamily) {
  cemrl_ros::ResetEpisode srv;
  srv.request.use_task = true;
  srv.request.task.name = "goal_direction";
  srv.request.task.params = {1.0};
  ASSERT_TRUE(policy().reset().call(srv));
  EXPECT_FALSE(srv.response.success) << srv.response.message;
  EXPECT_FALSE(srv.response.message.empty());
  // Still alive and stepping.
  const size_t from = policy().size();
  EXPECT_TRUE(policy().at(from + 3, kPatience).msg) << "the sim stopped";
}

TEST_F(SimLockstep, PauseStopsAndResumesTransitions) {
  const size_t from = policy().size();
  ASSERT_TRUE(policy().at(from + 5, kPatience).msg) << "not running";

  std_srvs::SetBool srv;
  srv.request.data = true;
  ASSERT_TRUE(policy().pause().call(srv));
  EXPECT_TRUE(srv.response.success);
  EXPECT_EQ(srv.response.message, "paused");
  const size_t paused_size = policy().size();

  // Longer than the action timeout, so that not even timeout steps happen. Only what
  // was in flight when the call returned may still come in, however late a loaded
  // machine delivers it: one transition, or an episode's last one and the reset marker
  // the sim publishes right after it.
  const double quiet = 3 * g_action_timeout;
  EXPECT_FALSE(policy().waitUntil(
      [&](const std::vector<Received>& log) { return log.size() > paused_size + 2; },
      0.2 + quiet))
      << "transitions while paused: " << policy().size() - paused_size;

  srv.request.data = false;
  ASSERT_TRUE(policy().pause().call(srv));
  EXPECT_TRUE(srv.response.success);
  EXPECT_EQ(srv.response.message, "running");
  const size_t resumed_size = policy().size();
  ASSERT_TRUE(policy().at(resumed_size + 5, kPatience).msg) << "did not resume";
  // Seamless: the sim's clock stood still while paused.
  EXPECT_TRUE(sequence(policy().log(), from, resumed_size + 6));
}

TEST_F(SimLockstep, RejectsMalformedActionsAndKeepsRunning) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // A NaN answer alone counts as no answer.
  ASSERT_NO_FATAL_FAILURE(expectTimeout([&](const Transition& t) {
    policy().answer(t, {nan, 0, 0, 0, 0, 0});
  }));
  // Bad answers before a good one: the good one still steps it.
  const size_t i = policy().hold(g_action_timeout, 2);
  ASSERT_NE(i, kNone);
  const Transition held = *policy().at(i, 0).msg;
  policy().answer(held, {0.1, 0.2, 0.3});                   // wrong length
  policy().answer(held, Actions(kActionDim + 1, 0.1));
  policy().answer(held, {0.1, nan, 0.1, 0.1, 0.1, 0.1});  // not finite
  policy().answer(held, {0.1, 0.1, inf, 0.1, 0.1, 0.1});
  policy().answer(held, {0.1, 0.1, 0.1, -inf, 0.1, 0.1});
  const Received next = stepHeld(i, kProbe);
  ASSERT_TRUE(next.msg);
  EXPECT_TRUE(stepHeld(i + 1, kCruise).msg);
}

TEST_F(SimLockstep, ClipsOutOfRangeActions) {
  const size_t i = policy().hold(g_action_timeout);
  ASSERT_NE(i, kNone);
  const Received next =
      stepHeld(i, {5.0, -5.0, 1.5, -1.000001, 0.5, 1.0}, {1.0, -1.0, 1.0, -1.0, 0.5, 1.0});
  ASSERT_TRUE(next.msg);
}

TEST_F(SimLockstep, IgnoresAnswersWithTheWrongStamp) {
  // A late answer (previous transition's stamp) and one a nanosecond off: both ignored.
  ASSERT_NO_FATAL_FAILURE(expectTimeout([&](const Transition& t) {
    policy().answer(t, kCruise, t.header.stamp - ros::Duration(kDt));
    policy().answer(t, kCruise, t.header.stamp + ros::Duration(0, 1));
  }));
  // Ignored answers do not use up the step: the right one after them counts.
  const size_t i = policy().hold(g_action_timeout);
  ASSERT_NE(i, kNone);
  const Transition held = *policy().at(i, 0).msg;
  policy().answer(held, kCruise, held.header.stamp - ros::Duration(kDt));
  EXPECT_TRUE(stepHeld(i, kProbe).msg);
}

// Everything this node saw, from the first reset marker on, across all the tests.
TEST_F(SimLockstep, WholeRunIsConsistent) {
  const std::vector<Received> log = policy().log();
  size_t first = 0;
  while (first < log.size() && !log[first].msg->reset) ++first;
  ASSERT_LT(first + g_episode_length, log.size()) << "too few transitions";
  EXPECT_TRUE(sequence(log, first, log.size()));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_lockstep_test");
  ros::NodeHandle nh;
  if (!nh.getParam("sim/env/episode_length", g_episode_length) ||
      !nh.getParam("sim/action_timeout", g_action_timeout)) {
    ROS_FATAL("sim/env/episode_length and sim/action_timeout must be set (sim_lockstep.test)");
    return 1;
  }
  ros::AsyncSpinner spinner(1);  // transitions arrive while the tests wait
  spinner.start();
  Policy policy(nh);
  g_policy = &policy;
  // Startup of the sim (and of this node) on a slow machine.
  if (!policy.connect(30.0)) ROS_ERROR("sim_lockstep: no connection to the sim");
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  g_policy = nullptr;
  return rc;
}
