// demo_recovery.test: the demo graph in real time recovers from dead nodes by itself.
// The inference node, then the policy node, is killed with SIGKILL (a crash, as in
// issue 47); roslaunch respawns each after respawn_delay. Checked: beliefs and fresh
// actions (published by the new policy process) resume within a bound, and while the
// policy acts without beliefs its diagnostics reach ERROR and clear again afterwards.
#include <signal.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include "cemrl_ros/Action.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"

namespace {

using diagnostic_msgs::DiagnosticStatus;
using Clock = std::chrono::steady_clock;

constexpr double kStartup = 40.0;  // s: launch, model loads, on a loaded machine
// A respawn takes the demo's respawn_delay (2 s in the .test) plus a process start and
// a checkpoint load (about a second here); the bound leaves room for a loaded machine.
constexpr double kRecovery = 20.0;
constexpr double kRespawnDelay = 2.0;  // demo_recovery.test

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

class Demo {
 public:
  Demo() {
    ros::NodeHandle nh;
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh.subscribe("transition", 1000, &Demo::onTransition, this, hints));
    subs_.push_back(nh.subscribe("belief", 1000, &Demo::onBelief, this, hints));
    subs_.push_back(nh.subscribe("action", 1000, &Demo::onAction, this, hints));
    subs_.push_back(nh.subscribe("/diagnostics", 100, &Demo::onDiagnostics, this));
  }

  bool waitUntil(const std::function<bool()>& done, double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                        [&] { return !ros::ok() || done(); }) &&
           ros::ok();
  }
  // Read inside waitUntil (the lock is held there).
  Clock::time_point last_transition, last_belief, last_action;
  Clock::time_point last_policy_error, last_policy_ok;  // level ERROR / below ERROR
  std::string policy_error_message;
  size_t transitions = 0, beliefs = 0, actions = 0;

 private:
  void onTransition(const cemrl_ros::Transition::ConstPtr&) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++transitions;
    last_transition = Clock::now();
    cv_.notify_all();
  }
  void onBelief(const cemrl_ros::TaskBelief::ConstPtr&) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++beliefs;
    last_belief = Clock::now();
    cv_.notify_all();
  }
  void onAction(const cemrl_ros::Action::ConstPtr&) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++actions;
    last_action = Clock::now();
    cv_.notify_all();
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : m->status) {
      const std::string suffix = ": policy";
      if (s.name.size() < suffix.size() ||
          s.name.compare(s.name.size() - suffix.size(), suffix.size(), suffix) != 0) {
        continue;
      }
      if (s.level == DiagnosticStatus::ERROR) {
        last_policy_error = Clock::now();
        policy_error_message = s.message;
      } else {
        last_policy_ok = Clock::now();
      }
    }
    cv_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<ros::Subscriber> subs_;
};

// The pid of a running node, from its own XML-RPC API (getPid); -1 if it does not answer.
int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return -1;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue request, response;
  request[0] = ros::this_node::getName();
  if (!client.execute("getPid", request, response) || response.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      response.size() != 3 || static_cast<int>(response[0]) != 1) {
    return -1;
  }
  return static_cast<int>(response[2]);
}

Demo* g_demo = nullptr;

bool running(const Demo& d, Clock::time_point after) {
  return d.last_transition > after && d.last_belief > after && d.last_action > after;
}

// Kills `node` with SIGKILL; the time of the kill, or nullopt.
bool killNode(const std::string& node, Clock::time_point& at) {
  const int pid = nodePid(node);
  if (pid <= 0) {
    ADD_FAILURE() << "no pid for " << node;
    return false;
  }
  at = Clock::now();
  if (kill(pid, SIGKILL) != 0) {
    ADD_FAILURE() << "kill " << pid << " (" << node << ") failed";
    return false;
  }
  ROS_INFO("demo_recovery: killed %s (pid %d)", node.c_str(), pid);
  return true;
}

TEST(DemoRecovery, BeliefsAndActionsResumeAfterCrashesAndTheOutageIsAnError) {
  Demo& demo = *g_demo;
  const Clock::time_point start = Clock::now();
  ASSERT_TRUE(demo.waitUntil([&] { return demo.actions > 20 && running(demo, start); }, kStartup))
      << "the demo never ran: " << demo.transitions << " transitions, " << demo.beliefs
      << " beliefs, " << demo.actions << " actions";

  // Inference dies: the policy goes on acting (on its last belief), beliefs stop, and the
  // policy says so at ERROR; the respawned node's beliefs come back and the ERROR clears.
  Clock::time_point killed;
  ASSERT_TRUE(killNode("/inference", killed));
  ASSERT_TRUE(demo.waitUntil([&] { return demo.last_policy_error > killed; }, kRecovery))
      << "the policy's diagnostics never went to ERROR while it had no beliefs";
  ROS_INFO("demo_recovery: policy ERROR after %.1f s: %s",
           std::chrono::duration<double>(demo.last_policy_error - killed).count(),
           demo.policy_error_message.c_str());
  EXPECT_NE(demo.policy_error_message.find("stale or prior belief"), std::string::npos)
      << demo.policy_error_message;
  // Actions went on through the outage: some after the ERROR was seen.
  ASSERT_TRUE(demo.waitUntil([&] { return demo.last_action > demo.last_policy_error; }, 5.0))
      << "the policy stopped acting without beliefs";
  // Beliefs resume: the first after the kill plus the respawn delay can only come from
  // the new process.
  const auto respawned = killed + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(kRespawnDelay * 0.75));
  ASSERT_TRUE(demo.waitUntil([&] { return demo.last_belief > respawned; }, kRecovery))
      << "no beliefs within " << kRecovery << " s of the inference node's death";
  const double belief_gap = since(killed);
  ROS_INFO("demo_recovery: beliefs back %.1f s after the kill", belief_gap);
  EXPECT_GE(belief_gap, kRespawnDelay * 0.75) << "beliefs came back before the respawn delay";
  const Clock::time_point beliefs_back = Clock::now();
  ASSERT_TRUE(demo.waitUntil([&] { return demo.last_policy_ok > beliefs_back; }, 10.0))
      << "the policy's diagnostics stay at ERROR after beliefs came back";
  ASSERT_TRUE(demo.waitUntil([&] { return running(demo, beliefs_back); }, 5.0));

  // Policy dies: actions stop; the respawned policy acts again.
  ASSERT_TRUE(killNode("/policy", killed));
  const auto policy_respawned = killed + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(kRespawnDelay * 0.75));
  ASSERT_TRUE(demo.waitUntil([&] { return demo.last_action > policy_respawned; }, kRecovery))
      << "no actions within " << kRecovery << " s of the policy node's death";
  ROS_INFO("demo_recovery: actions back %.1f s after the kill", since(killed));
  const Clock::time_point actions_back = Clock::now();
  // And the whole loop runs on: transitions, beliefs and actions.
  const size_t actions_then = demo.actions;
  EXPECT_TRUE(demo.waitUntil(
      [&] { return running(demo, actions_back) && demo.actions > actions_then + 20; }, 10.0))
      << "the loop did not run on after the policy's respawn";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "demo_recovery_test");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  g_demo = new Demo();  // never deleted: the spinner delivers to it until shutdown
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
