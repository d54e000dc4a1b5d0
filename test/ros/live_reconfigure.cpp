// live_reconfigure.test: dynamic_reconfigure on running nodes, through the C++ client
// (what dynparam and rqt_reconfigure call), on the shipped weights:
//  - policy_node (fed by this test with one fixed transition and belief, new stamps):
//    its settings start from its private parameters; deterministic gives the same action
//    for the same input, sampled (deterministic false) differing ones, and back again
//    the deterministic action; a request with an unknown ablation is refused whole; each
//    change and refusal is in its diagnostics;
//  - sim_node (realtime, driven by gait_node in the namespace robot): settings from its
//    parameters and env.trigger, a new time trigger interval and rate take effect, a bad
//    interval and an unknown trigger mode are refused; its odom has REP 105 frames, the
//    transitions' stamps and the torso's forward velocity (steps 20 to 60 of a fresh
//    episode);
//  - gait_node: amplitude 0 stops the gait.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/client.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>

#include "cemrl/model/cemrl_model.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/GaitConfig.h"
#include "cemrl_ros/PolicyConfig.h"
#include "cemrl_ros/ResetEpisode.h"
#include "cemrl_ros/SimConfig.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"

namespace {

using cemrl_ros::Action;
using cemrl_ros::TaskBelief;
using cemrl_ros::Transition;

constexpr double kPatience = 20.0;  // s, for anything on a loaded CI machine

// Everything the test listens to, under one lock.
class Listener {
 public:
  Listener() {
    ros::NodeHandle nh;
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh.subscribe("action", 1000, &Listener::onPolicyAction, this, hints));
    subs_.push_back(nh.subscribe("robot/transition", 10000, &Listener::onTransition, this, hints));
    subs_.push_back(nh.subscribe("robot/action", 10000, &Listener::onGaitAction, this, hints));
    subs_.push_back(nh.subscribe("robot/odom", 10000, &Listener::onOdom, this, hints));
    subs_.push_back(nh.subscribe("/diagnostics", 100, &Listener::onDiagnostics, this));
  }

  bool waitUntil(const std::function<bool()>& done, double timeout = kPatience) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                        [&] { return !ros::ok() || done(); }) &&
           ros::ok();
  }
  // The value of `key` in the latest diagnostics status of `task` from `node` ("" while
  // none came). Caller holds the lock (inside waitUntil).
  std::string diagnostic(const std::string& node, const std::string& task,
                         const std::string& key) const {
    for (const auto& [name, status] : diagnostics_) {
      // diagnostic_updater names them "<private namespace without its />: <task>".
      if (name != node + ": " + task) continue;
      for (const auto& kv : status.values) {
        if (kv.key == key) return kv.value;
      }
    }
    return "";
  }

  std::unique_lock<std::mutex> lock() { return std::unique_lock<std::mutex>(mutex_); }

  // Filled by the callbacks, read under lock() or inside waitUntil.
  std::map<ros::Time, Action::ConstPtr> policy_actions;
  std::vector<Transition::ConstPtr> transitions;
  std::vector<Action::ConstPtr> gait_actions;
  std::vector<nav_msgs::Odometry::ConstPtr> odoms;
  std::vector<double> transition_arrivals;  // wall s

 private:
  template <typename F>
  void locked(F f) {
    std::lock_guard<std::mutex> lock(mutex_);
    f();
    cv_.notify_all();
  }
  void onPolicyAction(const Action::ConstPtr& m) {
    locked([&] { policy_actions[m->header.stamp] = m; });
  }
  void onTransition(const Transition::ConstPtr& m) {
    locked([&] {
      transitions.push_back(m);
      transition_arrivals.push_back(ros::WallTime::now().toSec());
    });
  }
  void onGaitAction(const Action::ConstPtr& m) { locked([&] { gait_actions.push_back(m); }); }
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) { locked([&] { odoms.push_back(m); }); }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    locked([&] {
      for (const auto& s : m->status) diagnostics_[s.name] = s;
    });
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diagnostics_;
  // Last, so destroyed first: no callback runs into the members above once they go.
  std::vector<ros::Subscriber> subs_;
};

class LiveReconfigure : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string checkpoint;
    ASSERT_TRUE(ros::NodeHandle("~").getParam("checkpoint", checkpoint));
    const auto model = cemrl::CemrlModel::load(checkpoint);
    obs_dim_ = static_cast<int>(model->config().sac.obs_dim);
    action_dim_ = static_cast<int>(model->config().sac.action_dim);
    classes_ = model->config().encoder.num_classes;
    latent_ = model->config().encoder.latent_dim;
    listener_ = new Listener();
    ros::NodeHandle nh;
    transition_pub_ = new ros::Publisher(nh.advertise<Transition>("transition", 100, false));
    belief_pub_ = new ros::Publisher(nh.advertise<TaskBelief>("belief", 100, false));
    // Until the policy is connected and has loaded the checkpoint, inputs go unanswered.
    bool answered = false;
    for (int attempt = 0; attempt < 100 && !answered && ros::ok(); ++attempt) {
      answered = !act(0.3).empty();
    }
    ASSERT_TRUE(answered) << "the policy never answered: did it load " << checkpoint << "?";
  }

  // The policy's action for the test's one fixed input, under a new stamp; empty when
  // none came within `timeout` (s).
  static std::vector<double> act(double timeout = kPatience) {
    const ros::Time stamp(1000.0 + 0.05 * ++tick_);
    Transition t;
    t.header.stamp = stamp;
    t.header.frame_id = "world";
    t.episode = 1;
    t.step = static_cast<uint32_t>(tick_);
    t.state.assign(obs_dim_, 0.0);
    t.action.assign(action_dim_, 0.0);
    for (int i = 0; i < obs_dim_; ++i) t.next_state.push_back(0.3 * std::sin(1.0 + i));
    t.task.name = "goal_velocity";
    t.task.index = -1;
    t.task.params = {1.5};
    TaskBelief b;
    b.header.stamp = stamp;
    b.episode = 1;
    b.step = t.step;
    b.class_probs.assign(classes_, 1.0f / static_cast<float>(classes_));
    b.most_likely_class = 0;
    for (int i = 0; i < latent_; ++i) b.z.push_back(0.2f * static_cast<float>(i + 1));
    b.z_variance.assign(latent_, 0.1f);
    b.class_means.assign(classes_ * latent_, 0.0f);
    b.class_variances.assign(classes_ * latent_, 0.1f);
    b.context_length = 5;
    transition_pub_->publish(t);
    belief_pub_->publish(b);
    Action::ConstPtr answer;
    listener_->waitUntil(
        [&] {
          const auto it = listener_->policy_actions.find(stamp);
          if (it == listener_->policy_actions.end()) return false;
          answer = it->second;
          return true;
        },
        timeout);
    if (!answer) return {};
    return answer->action;
  }

  static Listener* listener_;  // never deleted: the spinner delivers until shutdown
  static ros::Publisher* transition_pub_;
  static ros::Publisher* belief_pub_;
  static int obs_dim_, action_dim_, classes_, latent_, tick_;
};
Listener* LiveReconfigure::listener_ = nullptr;
ros::Publisher* LiveReconfigure::transition_pub_ = nullptr;
ros::Publisher* LiveReconfigure::belief_pub_ = nullptr;
int LiveReconfigure::obs_dim_ = 0, LiveReconfigure::action_dim_ = 0,
    LiveReconfigure::classes_ = 0, LiveReconfigure::latent_ = 0, LiveReconfigure::tick_ = 0;

template <typename Config>
Config current(dynamic_reconfigure::Client<Config>& client) {
  Config c;
  EXPECT_TRUE(client.getCurrentConfiguration(c, ros::Duration(kPatience)))
      << "no parameter_updates from the node";
  return c;
}

TEST_F(LiveReconfigure, PolicyStartsFromItsParameters) {
  dynamic_reconfigure::Client<cemrl_ros::PolicyConfig> client("policy");
  const cemrl_ros::PolicyConfig c = current(client);
  // live_reconfigure.test sets these apart from the .cfg's defaults (0.1 s, checkpoint).
  EXPECT_EQ(c.belief_timeout, 0.3);
  EXPECT_EQ(c.ablation, "none");
  EXPECT_TRUE(c.deterministic);
}

TEST_F(LiveReconfigure, PolicySampledAndBackToDeterministic) {
  const std::vector<double> first = act();
  ASSERT_EQ(static_cast<int>(first.size()), action_dim_);
  EXPECT_EQ(act(), first) << "deterministic: the same action for the same input";

  dynamic_reconfigure::Client<cemrl_ros::PolicyConfig> client("policy");
  cemrl_ros::PolicyConfig c = current(client);
  c.deterministic = false;
  ASSERT_TRUE(client.setConfiguration(c));
  EXPECT_FALSE(c.deterministic) << "the node's answer: the settings in force";
  const std::vector<double> sampled1 = act();
  const std::vector<double> sampled2 = act();
  EXPECT_NE(sampled1, first) << "sampled: not the mean action";
  EXPECT_NE(sampled2, sampled1) << "sampled: differing actions for the same input";
  EXPECT_TRUE(listener_->waitUntil([] {
    return listener_->diagnostic("policy", "policy", "actions") == "sampled" &&
           listener_->diagnostic("policy", "policy", "last reconfiguration") ==
               "deterministic true -> false";
  })) << "the change is not in the policy's diagnostics";

  c.deterministic = true;
  ASSERT_TRUE(client.setConfiguration(c));
  EXPECT_EQ(act(), first) << "deterministic again: the mean action once more";
}

TEST_F(LiveReconfigure, PolicyRefusesAnUnknownAblationWhole) {
  const std::vector<double> before = act();
  dynamic_reconfigure::Client<cemrl_ros::PolicyConfig> client("policy");
  cemrl_ros::PolicyConfig c = current(client);
  c.ablation = "bogus";
  c.deterministic = false;
  ASSERT_TRUE(client.setConfiguration(c));
  EXPECT_EQ(c.ablation, "none") << "refused: the settings in force come back";
  EXPECT_TRUE(c.deterministic) << "a refused request changes nothing, not even its good part";
  EXPECT_EQ(act(), before) << "still deterministic";
  EXPECT_TRUE(listener_->waitUntil([] {
    return listener_->diagnostic("policy", "policy", "last refused reconfiguration")
               .find("~ablation must be checkpoint, none, noise or constant, got 'bogus'") !=
           std::string::npos;
  })) << "the refusal is not in the policy's diagnostics";
}

TEST_F(LiveReconfigure, SimStartsFromItsParametersAndItsTrigger) {
  dynamic_reconfigure::Client<cemrl_ros::SimConfig> client("robot/sim");
  const cemrl_ros::SimConfig c = current(client);
  EXPECT_EQ(c.action_timeout, 0.7);
  EXPECT_EQ(c.rate, 20.0) << "1 / dt of the cheetah";
  EXPECT_EQ(c.trigger_mode, "time");
  EXPECT_EQ(c.min_interval_steps, 50);
  EXPECT_EQ(c.max_interval_steps, 60);
}

// Steps between the task changes of transitions from index `from` on, within episodes.
std::vector<int> changeGaps(const std::vector<Transition::ConstPtr>& ts, size_t from) {
  std::vector<int> gaps;
  int last_change = -1;
  for (size_t i = std::max<size_t>(from, 1); i < ts.size(); ++i) {
    const Transition& a = *ts[i - 1];
    const Transition& b = *ts[i];
    if (b.reset || a.episode != b.episode) {
      last_change = -1;
      continue;
    }
    if (a.task.params != b.task.params || a.task.index != b.task.index) {
      if (last_change >= 0) gaps.push_back(static_cast<int>(b.step) - last_change);
      last_change = static_cast<int>(b.step);
    }
  }
  return gaps;
}

TEST_F(LiveReconfigure, SimTakesANewTriggerAndRateAndRefusesABadInterval) {
  dynamic_reconfigure::Client<cemrl_ros::SimConfig> client("robot/sim");
  cemrl_ros::SimConfig c = current(client);
  c.min_interval_steps = c.max_interval_steps = 5;
  c.rate = 40.0;
  ASSERT_TRUE(client.setConfiguration(c));
  EXPECT_EQ(c.max_interval_steps, 5);
  size_t from = 0;
  ASSERT_TRUE(listener_->waitUntil([&] {
    from = listener_->transitions.size();
    return from > 0;
  })) << "no transitions from the sim";
  // A few changes under the new interval: every gap between them is 5 steps.
  std::vector<int> gaps;
  ASSERT_TRUE(listener_->waitUntil([&] {
    // Past the first two, which may have been on their way before the change.
    gaps = changeGaps(listener_->transitions, from + 2);
    return gaps.size() >= 3;
  })) << "the task does not change every 5 steps";
  for (int gap : gaps) EXPECT_EQ(gap, 5);
  // 40 Hz (from 20): over the last 40 arrivals.
  {
    const size_t start = listener_->transition_arrivals.size();
    ASSERT_TRUE(listener_->waitUntil([&] { return listener_->transition_arrivals.size() >= start + 41; }));
    const auto lock = listener_->lock();
    const double span =
        listener_->transition_arrivals[start + 40] - listener_->transition_arrivals[start];
    EXPECT_GT(40.0 / span, 30.0) << "stepping at " << 40.0 / span << " Hz, asked for 40";
  }

  cemrl_ros::SimConfig bad = c;
  bad.min_interval_steps = 10;
  bad.max_interval_steps = 5;
  ASSERT_TRUE(client.setConfiguration(bad));
  EXPECT_EQ(bad.min_interval_steps, 5) << "refused: the settings in force come back";
  EXPECT_EQ(bad.max_interval_steps, 5);
  EXPECT_TRUE(listener_->waitUntil([] {
    return listener_->diagnostic("robot/sim", "simulation", "last refused reconfiguration")
                   .find("got 10 and 5") != std::string::npos &&
           listener_->diagnostic("robot/sim", "simulation", "trigger") ==
               "time, every 5-5 steps";
  })) << "the refusal or the trigger is not in the sim's diagnostics";

  // dynamic_reconfigure does not check a string against its enum: the sim does.
  cemrl_ros::SimConfig unknown = c;
  unknown.trigger_mode = "sometimes";
  unknown.rate = 30.0;
  ASSERT_TRUE(client.setConfiguration(unknown));
  EXPECT_EQ(unknown.trigger_mode, "time");
  EXPECT_EQ(unknown.rate, 40.0) << "refused whole";
  EXPECT_TRUE(listener_->waitUntil([] {
    return listener_->diagnostic("robot/sim", "simulation", "last refused reconfiguration")
               .find("trigger_mode: unknown trigger mode 'sometimes'") != std::string::npos;
  })) << "the refusal of an unknown trigger mode is not in the sim's diagnostics";
}

TEST_F(LiveReconfigure, OdomIsTheTorsosGroundTruthInRep105Frames) {
  // A fresh episode: the open-loop gait may have flipped the cheetah by now, and an
  // upright one runs forward from its first second on.
  cemrl_ros::ResetEpisode reset;
  ASSERT_TRUE(ros::service::call("robot/sim/reset_episode", reset) && reset.response.success)
      << reset.response.message;
  const uint32_t episode = reset.response.episode;
  // Steps 20 to 60 of it (1 to 3 s of simulated time), and the transitions of their stamps.
  std::vector<nav_msgs::Odometry::ConstPtr> odoms;
  std::map<ros::Time, Transition::ConstPtr> by_stamp;
  ASSERT_TRUE(listener_->waitUntil([&] {
    by_stamp.clear();
    for (const auto& t : listener_->transitions) {
      if (t->episode == episode) by_stamp[t->header.stamp] = t;
    }
    odoms.clear();
    for (const auto& o : listener_->odoms) {
      const auto t = by_stamp.find(o->header.stamp);
      if (t != by_stamp.end() && t->second->step >= 20 && t->second->step < 60) odoms.push_back(o);
    }
    return odoms.size() >= 40;
  })) << "no odom with the stamps of steps 20 to 60 of episode " << episode << ": "
      << odoms.size();
  double odom_vx = 0.0, transition_vx = 0.0, speed = 0.0;
  int n = 0;
  for (const auto& odom : odoms) {
    const nav_msgs::Odometry& o = *odom;
    EXPECT_EQ(o.header.frame_id, "world");
    EXPECT_EQ(o.child_frame_id, "robot/base_link") << "the sim's frame_prefix";
    const auto t = by_stamp.find(o.header.stamp);
    // The twist is in the base frame: into the world to compare with the forward speed.
    const auto& q = o.pose.pose.orientation;
    const tf2::Matrix3x3 rotation(tf2::Quaternion(q.x, q.y, q.z, q.w));
    const tf2::Vector3 world =
        rotation * tf2::Vector3(o.twist.twist.linear.x, o.twist.twist.linear.y, o.twist.twist.linear.z);
    odom_vx += world.x();
    transition_vx += t->second->forward_velocity;
    speed += std::abs(t->second->forward_velocity);
    ++n;
  }
  ASSERT_EQ(n, 40);
  odom_vx /= n;
  transition_vx /= n;
  // The open-loop gait's direction depends on its phase at the episode's start (its
  // time base is the stamps), so not the sign: the torso moves, and odom says how fast
  // as the transitions' displacement (forward_velocity) and odom's own poses do.
  EXPECT_GT(speed / n, 0.2) << "the gait moves the cheetah: m/s, mean over " << n << " steps";
  EXPECT_NEAR(odom_vx, transition_vx, 0.3)
      << "odom's forward velocity against the transitions' (mean over " << n << " steps)";
  const nav_msgs::Odometry& first = *odoms.front();
  const nav_msgs::Odometry& last = *odoms.back();
  const double moved = (last.pose.pose.position.x - first.pose.pose.position.x) /
                       (last.header.stamp - first.header.stamp).toSec();
  EXPECT_NEAR(odom_vx, moved, 0.3) << "odom's velocity against its own poses' displacement";
}

TEST_F(LiveReconfigure, GaitStopsAtAmplitudeZero) {
  dynamic_reconfigure::Client<cemrl_ros::GaitConfig> client("robot/gait");
  cemrl_ros::GaitConfig c = current(client);
  EXPECT_EQ(c.frequency, 3.5) << "from ~frequency, not the .cfg's 4 Hz";
  c.amplitude = 0.0;
  ASSERT_TRUE(client.setConfiguration(c));
  size_t from = 0;
  ASSERT_TRUE(listener_->waitUntil([&] {
    from = listener_->gait_actions.size();
    return true;
  }));
  // The first few may have been on their way before the change.
  ASSERT_TRUE(listener_->waitUntil([&] { return listener_->gait_actions.size() >= from + 8; }));
  {
    const auto lock = listener_->lock();
    for (size_t i = from + 3; i < from + 8; ++i) {
      const auto& a = listener_->gait_actions[i]->action;
      EXPECT_TRUE(std::all_of(a.begin(), a.end(), [](double x) { return x == 0.0; }))
          << "action " << i << " after amplitude 0";
    }
  }
  EXPECT_TRUE(listener_->waitUntil([] {
    return listener_->diagnostic("robot/gait", "gait", "amplitude") == "0" &&
           listener_->diagnostic("robot/gait", "gait", "last reconfiguration") ==
               "amplitude 0.6 -> 0";
  })) << "the change is not in the gait's diagnostics";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "live_reconfigure");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
