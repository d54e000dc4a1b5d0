// sim_logging.test: the sim's loggers as a user changes them with `rosconsole set`
// (which calls the node's set_logger_level service, as this test does).
//  - status lines (every 0.2 s) stop when ros.cemrl_ros.sim.status is set to WARN while
//    transitions keep coming, and come back at INFO;
//  - debug lines of ros.cemrl_ros.sim (an episode's start) only appear at DEBUG.
#include <algorithm>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <roscpp/SetLoggerLevel.h>

#include "cemrl_ros/Transition.h"

namespace {

constexpr double kPatience = 20.0;  // wall s for anything prompt on a loaded machine

bool isStatus(const rosgraph_msgs::Log& m) { return m.msg.rfind("episode ", 0) == 0; }
bool isEpisodeDebug(const rosgraph_msgs::Log& m) {
  return m.level == rosgraph_msgs::Log::DEBUG && m.msg.find("starts") != std::string::npos;
}

class SimLogging : public ::testing::Test {
 protected:
  void SetUp() override {
    rosout_ = nh_.subscribe<rosgraph_msgs::Log>("/rosout", 1000, [this](const rosgraph_msgs::Log::ConstPtr& m) {
      if (m->name != "/sim") return;
      std::lock_guard<std::mutex> lock(mutex_);
      if (isStatus(*m)) ++status_;
      if (isEpisodeDebug(*m)) ++debug_;
    });
    transitions_ = nh_.subscribe<cemrl_ros::Transition>(
        "transition", 1000, [this](const cemrl_ros::Transition::ConstPtr&) {
          std::lock_guard<std::mutex> lock(mutex_);
          ++steps_;
        });
    spinner_.start();
  }

  struct Counts {
    int status = 0, debug = 0, steps = 0;
  };
  Counts counts() {
    std::lock_guard<std::mutex> lock(mutex_);
    return {status_, debug_, steps_};
  }
  // Counts over the next `seconds` of wall time.
  Counts over(double seconds) {
    const Counts a = counts();
    ros::WallDuration(seconds).sleep();
    const Counts b = counts();
    return {b.status - a.status, b.debug - a.debug, b.steps - a.steps};
  }

  void setLevel(const std::string& logger, const std::string& level) {
    roscpp::SetLoggerLevel srv;
    srv.request.logger = logger;
    srv.request.level = level;
    ASSERT_TRUE(ros::service::call("/sim/set_logger_level", srv)) << logger << " " << level;
  }

  ros::NodeHandle nh_;
  ros::Subscriber rosout_, transitions_;
  std::mutex mutex_;
  int status_ = 0, debug_ = 0, steps_ = 0;
  ros::AsyncSpinner spinner_{1};
};

TEST_F(SimLogging, StatusLoggerSilencedAndDebugOnDemand) {
  // Only set_logger_level: on Debian 12 a roscpp node's get_loggers service (`rosconsole
  // list`) crashes in liblog4cxx (LogManager::getLoggerLS), ours and others alike.
  ASSERT_TRUE(ros::service::waitForService("/sim/set_logger_level", ros::Duration(kPatience)));

  // Stepping and reporting: 0.2 s status period, 10-step episodes at 20 Hz.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kPatience);
  while (counts().status < 3 && ros::WallTime::now() < deadline) ros::WallDuration(0.05).sleep();
  ASSERT_GE(counts().status, 3) << "no status lines on /rosout";
  Counts c = over(1.5);
  EXPECT_GE(c.status, 3) << "status lines at INFO";
  EXPECT_EQ(c.debug, 0) << "debug lines without DEBUG";

  setLevel("ros.cemrl_ros.sim.status", "warn");
  ros::WallDuration(0.5).sleep();  // what was in flight
  c = over(2.0);
  EXPECT_EQ(c.status, 0) << "status lines with ros.cemrl_ros.sim.status at WARN";
  EXPECT_GE(c.steps, 20) << "the sim stopped stepping";

  setLevel("ros.cemrl_ros.sim.status", "info");
  setLevel("ros.cemrl_ros.sim", "debug");
  ros::WallDuration(0.3).sleep();
  c = over(2.0);
  EXPECT_GE(c.status, 3) << "status lines back at INFO";
  EXPECT_GE(c.debug, 2) << "episode-start debug lines at DEBUG (10-step episodes at 20 Hz)";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_logging");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
