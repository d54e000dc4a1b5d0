// soak.test: a bounded soak of the whole system. Two robots (cheetah_1, cheetah_2), each
// the full loop of graph.launch in lockstep on the shipped model with goal changes every
// 100-300 steps, feed one trainer_node. Between two quiet moments (both sims paused,
// everything in flight taken) the test checks that
//  - no transition is lost between the sims and the trainer (the trainer's count of
//    received transitions grows by exactly what the robots published);
//  - the memory of every loop node stays flat (RSS at the start and at the end);
//  - the rates hold (ticks per second in the last third of the soak vs the first).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <xmlrpcpp/XmlRpc.h>

#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"
#include "trainer_fixture.h"

namespace {

using cemrl_ros::Transition;

constexpr double kPatience = 30.0;  // s, anything prompt on a loaded CI machine
constexpr double kWarmup = 5.0;     // s of running before the first measurement
constexpr double kSoak = 45.0;      // s between the two quiet moments
constexpr double kQuiet = 0.5;      // s without a transition: a paused sim has stopped
// RSS a loop node may gain over the soak: allocator noise and ROS's own lazily grown
// buffers, far below what a per-tick leak would cost over tens of thousands of ticks.
constexpr double kMaxGrowthKiB = 4096;
const std::vector<std::string> kRobots = {"cheetah_1", "cheetah_2"};
const std::vector<std::string> kLoopNodes = {"sim", "inference", "policy"};

// What one robot publishes, counted by this node.
class RobotCounter {
 public:
  RobotCounter(ros::NodeHandle nh, const std::string& robot) : robot_(robot) {
    sub_ = nh.subscribe(robot + "/transition", 10000, &RobotCounter::onTransition, this,
                        ros::TransportHints().tcpNoDelay());
  }
  uint64_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return all_;
  }
  uint64_t episodes() {
    std::lock_guard<std::mutex> lock(mutex_);
    return resets_;
  }
  uint64_t taskChanges() {
    std::lock_guard<std::mutex> lock(mutex_);
    return changes_;
  }
  double secondsSinceLast() {
    std::lock_guard<std::mutex> lock(mutex_);
    return (ros::WallTime::now() - last_).toSec();
  }
  const std::string& robot() const { return robot_; }

 private:
  void onTransition(const Transition::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++all_;
    if (m->reset) ++resets_;
    // A goal change inside an episode (the sim's time trigger).
    if (!m->reset && m->episode == last_episode_ && !m->task.params.empty() &&
        m->task.params != last_params_) {
      ++changes_;
    }
    last_episode_ = m->episode;
    last_params_ = m->task.params;
    last_ = ros::WallTime::now();
  }

  std::string robot_;
  std::mutex mutex_;
  uint64_t all_ = 0, resets_ = 0, changes_ = 0;
  uint32_t last_episode_ = 0;
  std::vector<double> last_params_;
  ros::WallTime last_ = ros::WallTime::now();
  ros::Subscriber sub_;  // last: destroyed first
};

// The process id of a node, from its own XML-RPC server; 0 if unknown.
int pidOf(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return 0;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return 0;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue request, response;
  request[0] = ros::this_node::getName();
  if (!client.execute("getPid", request, response) ||
      response.getType() != XmlRpc::XmlRpcValue::TypeArray || response.size() < 3) {
    return 0;
  }
  return static_cast<int>(response[2]);
}

// Resident set size of a process in KiB (VmRSS); -1 if unreadable.
double rssKiB(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kib = -1;
      in >> kib;
      return kib;
    }
    in.ignore(4096, '\n');
  }
  return -1;
}

void pauseSims(bool pause) {
  for (const std::string& robot : kRobots) {
    std_srvs::SetBool srv;
    srv.request.data = pause;
    const std::string name = robot + "/sim/pause";
    ASSERT_TRUE(ros::service::waitForService(name, ros::Duration(kPatience))) << name;
    ASSERT_TRUE(ros::service::call(name, srv)) << name;
    ASSERT_TRUE(srv.response.success) << name;
  }
}

struct Snapshot {
  trainer_test::TrainerDiag trainer;
  std::vector<uint64_t> published;      // per robot
  std::map<std::string, double> rss;    // KiB by node name
};

TEST(Soak, TwoRobotsIntoOneTrainerLoseNothingAndStayFlat) {
  ros::NodeHandle nh;
  // Never deleted: the spinner threads deliver to them until ros::shutdown() in main.
  std::vector<RobotCounter*> robots;
  for (const auto& r : kRobots) robots.push_back(new RobotCounter(nh, r));
  auto& trainer = *new trainer_test::Diagnostics(nh, "trainer");

  std::vector<std::string> nodes = {"/trainer"};
  for (const auto& r : kRobots) {
    for (const auto& n : kLoopNodes) nodes.push_back("/" + r + "/" + n);
  }
  std::map<std::string, int> pids;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kPatience);
  for (const auto& n : nodes) {
    while (ros::ok() && (pids[n] = pidOf(n)) == 0 && ros::WallTime::now() < deadline) {
      ros::WallDuration(0.1).sleep();
    }
    ASSERT_GT(pids[n], 0) << n << " never came up";
  }
  // Both loops running: every robot publishes.
  for (auto& r : robots) {
    while (ros::ok() && r->count() < 100 && ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GE(r->count(), 100u) << r->robot() << " does not run";
  }
  ASSERT_TRUE(trainer.waitFor([](const trainer_test::TrainerDiag& d) { return d.received >= 100; },
                              kPatience))
      << "the trainer receives nothing";
  ros::WallDuration(kWarmup).sleep();

  // A quiet moment: sims paused, nothing in flight, the trainer's count settled.
  const auto quiet = [&](Snapshot& s) {
    ASSERT_NO_FATAL_FAILURE(pauseSims(true));
    for (auto& r : robots) {
      const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(kPatience);
      while (r->secondsSinceLast() < kQuiet && ros::WallTime::now() < give_up) {
        ros::WallDuration(0.05).sleep();
      }
      ASSERT_GE(r->secondsSinceLast(), kQuiet) << r->robot() << " goes on while paused";
    }
    const auto diag = trainer.settled(kPatience);
    ASSERT_TRUE(diag) << "no settled trainer diagnostics; missing: " << trainer.missingKeys();
    s.trainer = *diag;
    for (auto& r : robots) s.published.push_back(r->count());
    for (const auto& n : nodes) s.rss[n] = rssKiB(pids[n]);
  };

  Snapshot start, end;
  ASSERT_NO_FATAL_FAILURE(quiet(start));
  ASSERT_NO_FATAL_FAILURE(pauseSims(false));
  const uint64_t episodes0 = robots[0]->episodes() + robots[1]->episodes();
  const uint64_t changes0 = robots[0]->taskChanges() + robots[1]->taskChanges();

  // Ticks of both robots per third of the soak.
  std::vector<double> rate;
  uint64_t before = start.published[0] + start.published[1];
  for (int third = 0; third < 3; ++third) {
    const ros::WallTime t0 = ros::WallTime::now();
    ros::WallDuration(kSoak / 3).sleep();
    const uint64_t now = robots[0]->count() + robots[1]->count();
    rate.push_back(static_cast<double>(now - before) / (ros::WallTime::now() - t0).toSec());
    before = now;
  }
  ASSERT_NO_FATAL_FAILURE(quiet(end));

  uint64_t published = 0;
  for (size_t i = 0; i < robots.size(); ++i) published += end.published[i] - start.published[i];
  const uint64_t received = end.trainer.received - start.trainer.received;
  const uint64_t episodes = robots[0]->episodes() + robots[1]->episodes() - episodes0;
  const uint64_t changes = robots[0]->taskChanges() + robots[1]->taskChanges() - changes0;
  ROS_INFO("soak: %.0f s, %lu transitions published, %lu received by the trainer, %lu episodes, "
           "%lu goal changes; ticks/s (both robots) %.0f / %.0f / %.0f",
           kSoak, static_cast<unsigned long>(published), static_cast<unsigned long>(received),
           static_cast<unsigned long>(episodes), static_cast<unsigned long>(changes), rate[0],
           rate[1], rate[2]);
  for (const auto& n : nodes) {
    ROS_INFO("soak: %s RSS %.1f MiB -> %.1f MiB", n.c_str(), start.rss[n] / 1024, end.rss[n] / 1024);
  }

  EXPECT_EQ(received, published) << "transitions lost between the sims and the trainer";
  EXPECT_EQ(end.trainer.rejected, start.trainer.rejected) << "the trainer rejected live transitions";
  EXPECT_GE(episodes, 4u) << "too short to be a soak: fewer than 4 episodes";
  EXPECT_GE(changes, 8u) << "too few goal changes inside episodes";
  for (const auto& n : nodes) {
    ASSERT_GT(start.rss[n], 0) << n;
    ASSERT_GT(end.rss[n], 0) << n << " is gone";
    // The trainer's replay buffer grows by design; it is reported above.
    if (n == "/trainer") continue;
    EXPECT_LE(end.rss[n] - start.rss[n], kMaxGrowthKiB) << n << " grows";
  }
  EXPECT_GE(rate[2], 0.5 * rate[0]) << "the loop slowed down over the soak";

  std::string out_dir;
  if (ros::param::get("/trainer/out_dir", out_dir) && !out_dir.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(out_dir, ignored);
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "soak");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  ros::shutdown();
  return rc;
}
