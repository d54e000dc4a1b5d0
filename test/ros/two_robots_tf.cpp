// two_robots_tf.test: two sims side by side in lockstep under /use_sim_time, with frame
// prefixes robot_1/ and robot_2/. Checks:
//  - exactly one node publishes /clock: robot_1's sim (robot_2's has publish_clock false);
//  - the stamps are simulated time (well below any wall-clock time), and robot_1's last
//    transition stamp is the last /clock;
//  - robot_1's loop acts under simulated time (the policy's actions are not the sim's
//    timeout zeros);
//  - joint_states carry frame_id robot_N/base_link, and no unprefixed base_link exists;
//  - tf2 lookups world -> robot_N/base_link and world -> robot_N/<leaf link> succeed at
//    the stamps of each robot's last transitions (both sims paused, so that the tf cache
//    holds them).
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "cemrl_ros/Transition.h"

namespace {

using cemrl_ros::Transition;

constexpr double kPatience = 30.0;   // wall s for anything the graph does promptly
constexpr size_t kTransitions = 300;  // per robot before the checks
constexpr size_t kLookups = 20;      // last transitions whose stamps are looked up
// Simulated time after a few minutes of lockstep stays far below this (about a day);
// wall-clock stamps are above 1.6e9 s.
constexpr double kSimTimeBelow = 1e5;

template <typename Pred>
bool waitFor(Pred pred, double seconds) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    if (pred()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return pred();
}

struct Robot {
  std::string ns, link;
  ros::Subscriber transition_sub, joint_sub;
  std::vector<Transition::ConstPtr> transitions;
  std::string joint_frame;
  ros::WallTime last_at;
};

class TwoRobots : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle pnh("~");
    std::vector<std::string> robots, links;
    ASSERT_TRUE(pnh.getParam("robots", robots));
    ASSERT_TRUE(pnh.getParam("links", links));
    ASSERT_EQ(robots.size(), links.size());
    robots_.resize(robots.size());
    for (size_t i = 0; i < robots.size(); ++i) {
      Robot& r = robots_[i];
      r.ns = robots[i];
      r.link = links[i];
      r.transition_sub = nh_.subscribe<Transition>(
          r.ns + "/transition", 10000, [this, &r](const Transition::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            r.transitions.push_back(m);
            r.last_at = ros::WallTime::now();
          });
      r.joint_sub = nh_.subscribe<sensor_msgs::JointState>(
          r.ns + "/joint_states", 100, [this, &r](const sensor_msgs::JointState::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            r.joint_frame = m->header.frame_id;
          });
    }
    clock_sub_ = nh_.subscribe<rosgraph_msgs::Clock>("/clock", 100,
                                                     [this](const rosgraph_msgs::Clock::ConstPtr& m) {
                                                       std::lock_guard<std::mutex> lock(mutex_);
                                                       last_clock_ = m->clock;
                                                     });
    spinner_.start();
  }

  size_t count(const Robot& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    return r.transitions.size();
  }

  void pause(const Robot& r, bool on) {
    std_srvs::SetBool srv;
    srv.request.data = on;
    const std::string name = r.ns + "/sim/pause";
    ASSERT_TRUE(ros::service::waitForService(name, ros::Duration(kPatience))) << name;
    ASSERT_TRUE(ros::service::call(name, srv)) << name;
  }

  ros::NodeHandle nh_;
  std::vector<Robot> robots_;
  ros::Subscriber clock_sub_;
  ros::Time last_clock_;
  std::mutex mutex_;
  tf2_ros::Buffer buffer_;  // default cache: 10 s of stamp time per frame
  tf2_ros::TransformListener listener_{buffer_};
  ros::AsyncSpinner spinner_{1};
};

std::vector<std::string> clockPublishers() {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  std::vector<std::string> nodes;
  if (!ros::master::execute("getSystemState", args, result, payload, true)) return nodes;
  for (int i = 0; i < payload[0].size(); ++i) {
    if (static_cast<std::string>(payload[0][i][0]) != "/clock") continue;
    for (int j = 0; j < payload[0][i][1].size(); ++j) nodes.push_back(payload[0][i][1][j]);
  }
  return nodes;
}

TEST_F(TwoRobots, OneClockSimTimeStampsAndTfForBothRobots) {
  bool sim_time = false;
  ASSERT_TRUE(ros::param::get("/use_sim_time", sim_time));
  EXPECT_TRUE(sim_time) << "lockstep launch files set /use_sim_time by default";

  for (const Robot& r : robots_) {
    ASSERT_TRUE(waitFor([&] { return count(r) >= kTransitions; }, kPatience))
        << r.ns << ": " << count(r) << " transitions in " << kPatience << " s";
  }
  EXPECT_EQ(clockPublishers(), std::vector<std::string>{"/robot_1/sim"});

  for (const Robot& r : robots_) pause(r, true);
  // Paused: nothing new for 0.5 s, and the last tf has come in.
  for (const Robot& r : robots_) {
    ASSERT_TRUE(waitFor(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          return (ros::WallTime::now() - r.last_at).toSec() > 0.5;
        },
        kPatience))
        << r.ns << " still publishing after pause";
  }

  std::lock_guard<std::mutex> lock(mutex_);
  const Robot& first = robots_[0];
  EXPECT_EQ(first.transitions.back()->header.stamp, last_clock_)
      << "/clock is robot_1's simulated time";
  size_t acted = 0;
  for (const auto& t : first.transitions) {
    for (double a : t->action) {
      if (a != 0.0) {
        ++acted;
        break;
      }
    }
  }
  // Only resets and the first step of the graph may carry zeros.
  EXPECT_GT(acted, first.transitions.size() / 2)
      << "robot_1's policy answered " << acted << " of " << first.transitions.size()
      << " transitions with actions (the others are the sim's timeout zeros)";

  for (const Robot& r : robots_) {
    const std::string prefix = r.ns + "/";
    EXPECT_EQ(r.joint_frame, prefix + "base_link") << r.ns << " joint_states frame_id";
    ros::Time previous;
    for (const auto& t : r.transitions) {
      ASSERT_LT(t->header.stamp.toSec(), kSimTimeBelow) << r.ns << ": not simulated time";
      ASSERT_GT(t->header.stamp, previous) << r.ns << ": stamps not increasing";
      previous = t->header.stamp;
    }
    const size_t n = r.transitions.size();
    for (size_t i = n - kLookups; i < n; ++i) {
      const ros::Time stamp = r.transitions[i]->header.stamp;
      for (const std::string& frame : {prefix + "base_link", prefix + r.link}) {
        std::string error;
        // Polled on the wall clock: Buffer's own timeout sleeps in ros::Time, which
        // stands still while the sims are paused.
        const bool ok = waitFor(
            [&] {
              error.clear();  // canTransform appends
              return buffer_.canTransform("world", frame, stamp, &error);
            }, 5.0);
        ASSERT_TRUE(ok) << "world -> " << frame << " at " << stamp << ": " << error;
        const geometry_msgs::TransformStamped tf = buffer_.lookupTransform("world", frame, stamp);
        EXPECT_EQ(tf.header.stamp, stamp);
        EXPECT_TRUE(std::isfinite(tf.transform.translation.x) &&
                    std::isfinite(tf.transform.translation.z));
      }
    }
  }
  EXPECT_FALSE(buffer_._frameExists("base_link")) << "an unprefixed base_link frame exists";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "two_robots_tf");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
