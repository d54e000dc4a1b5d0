// graph_hz.test: the loop in real time. Two roles in one binary:
//   --fixture  trains a tiny checkpoint (cemrl_train on ~train_config), announces it on
//              the latched checkpoint topic like a trainer, and stays up until shutdown;
//   (none)     the gtest: once the policy acts, every transition of a few seconds gets
//              its belief and action well inside one control period.
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "cemrl/model/cemrl_model.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/CheckpointInfo.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"
#include "graph_fixture.h"

namespace {

using cemrl_ros::Action;
using cemrl_ros::TaskBelief;
using cemrl_ros::Transition;

constexpr double kRate = 20.0;  // Hz, the sim's default

int runFixture(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  std::string config, dir;
  ros::Publisher pub;
  try {
    if (!pnh.getParam("train_config", config)) throw std::runtime_error("~train_config not set");
    dir = graph_test::makeTempDir("graph_hz_");
    const ros::WallTime start = ros::WallTime::now();
    const std::string path = graph_test::train(config, dir + "/a", 1);
    cemrl_ros::CheckpointInfo info;
    info.header.stamp = ros::Time::now();
    info.path = path;
    info.version = cemrl::CemrlModel::load(path)->version;
    pub = nh.advertise<cemrl_ros::CheckpointInfo>("checkpoint", 1, true);
    pub.publish(info);
    ROS_INFO("checkpoint_fixture: announced %s (version %u) after %.1f s of training", path.c_str(),
             info.version, (ros::WallTime::now() - start).toSec());
  } catch (const std::exception& e) {
    ROS_FATAL("checkpoint_fixture: %s", e.what());
    return 1;
  }
  ros::spin();  // the latched message lives as long as this publisher
  std::filesystem::remove_all(dir);
  return 0;
}

// Arrival times on this node, by stamp.
class Timing {
 public:
  explicit Timing(ros::NodeHandle nh) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh.subscribe("transition", 1000, &Timing::onTransition, this, hints));
    subs_.push_back(nh.subscribe("belief", 1000, &Timing::onBelief, this, hints));
    subs_.push_back(nh.subscribe("action", 1000, &Timing::onAction, this, hints));
  }
  struct Entry {
    Transition::ConstPtr transition;
    ros::WallTime at, belief_at, action_at;
    int beliefs = 0, actions = 0;
  };
  bool waitForActions(double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout), [&] {
      return actions_ > 0 || !ros::ok();
    }) && actions_ > 0;
  }
  std::vector<Entry> since(const ros::WallTime& from) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Entry> out;
    for (const auto& [stamp, e] : entries_) {
      if (e.transition && e.at >= from) out.push_back(e);
    }
    return out;
  }

 private:
  void onTransition(const Transition::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& e = entries_[m->header.stamp];
    e.transition = m;
    e.at = ros::WallTime::now();
  }
  void onBelief(const TaskBelief::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& e = entries_[m->header.stamp];
    e.belief_at = ros::WallTime::now();
    ++e.beliefs;
  }
  void onAction(const Action::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& e = entries_[m->header.stamp];
    e.action_at = ros::WallTime::now();
    ++e.actions;
    ++actions_;
    cv_.notify_all();
  }

  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<ros::Time, Entry> entries_;
  int actions_ = 0;
};

Timing* g_timing = nullptr;

TEST(GraphRealTime, AnswersEachTransitionWithinItsControlPeriod) {
  ASSERT_TRUE(g_timing);
  ASSERT_TRUE(g_timing->waitForActions(40.0)) << "the policy never acted (no checkpoint?)";
  const ros::WallTime from = ros::WallTime::now() + ros::WallDuration(0.5);
  ros::WallDuration(3.5).sleep();
  std::vector<Timing::Entry> entries = g_timing->since(from);
  if (!entries.empty()) entries.pop_back();  // its answers may still be in flight
  ASSERT_GE(entries.size(), static_cast<size_t>(2.0 * kRate)) << "transitions in 3 s";
  double worst = 0;
  for (const Timing::Entry& e : entries) {
    const Transition& t = *e.transition;
    const bool final = t.done || t.truncated;
    EXPECT_EQ(e.beliefs, 1) << "episode " << t.episode << " step " << t.step;
    EXPECT_EQ(e.actions, final ? 0 : 1) << "episode " << t.episode << " step " << t.step;
    if (final || e.actions != 1) continue;
    const double latency = (e.action_at - e.at).toSec();
    worst = std::max(worst, latency);
    // The sim applies the latest action at its next step, one period later: the answer
    // must come before. Half a period would leave too little for three process hops on
    // a loaded 2-core machine.
    EXPECT_LT(latency, 1.0 / kRate) << "episode " << t.episode << " step " << t.step;
  }
  std::cout << "[ graph ] " << entries.size() << " transitions in real time, worst "
            << "transition -> action " << 1e3 * worst << " ms" << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "graph_hz_test");
  ros::NodeHandle nh, pnh("~");
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--fixture") return runFixture(nh, pnh);
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  Timing timing(nh);
  g_timing = &timing;
  const int rc = RUN_ALL_TESTS();
  g_timing = nullptr;
  spinner.stop();
  return rc;
}
