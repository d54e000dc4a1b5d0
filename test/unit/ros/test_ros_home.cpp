// rosHome(): $ROS_HOME, else $HOME/.ros, else /tmp/.ros; the trainer's default out_dir is
// rosHome()/cemrl_trainer.
#include <cstdlib>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "cemrl_ros/ros_home.h"
#include "cemrl_ros/trainer_node.h"

namespace {

// Sets (or unsets) an environment variable for one test and restores it after.
class EnvVar {
 public:
  EnvVar(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~EnvVar() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(RosHome, RosHomeWins) {
  EnvVar home("HOME", "/home/someone");
  EnvVar ros_home("ROS_HOME", "/var/lib/robot/ros");
  EXPECT_EQ(cemrl_ros::rosHome(), "/var/lib/robot/ros");
}

TEST(RosHome, HomeDotRosWithoutRosHome) {
  EnvVar home("HOME", "/home/someone");
  EnvVar ros_home("ROS_HOME", nullptr);
  EXPECT_EQ(cemrl_ros::rosHome(), "/home/someone/.ros");
}

TEST(RosHome, EmptyRosHomeIsUnset) {
  EnvVar home("HOME", "/home/someone");
  EnvVar ros_home("ROS_HOME", "");
  EXPECT_EQ(cemrl_ros::rosHome(), "/home/someone/.ros");
}

TEST(RosHome, NoHomeAtAll) {
  EnvVar home("HOME", nullptr);
  EnvVar ros_home("ROS_HOME", nullptr);
  EXPECT_EQ(cemrl_ros::rosHome(), "/tmp/.ros");
}

TEST(RosHome, TrainerOutDirFollowsRosHome) {
  EnvVar home("HOME", "/home/someone");
  {
    EnvVar ros_home("ROS_HOME", "/var/lib/robot/ros");
    EXPECT_EQ(cemrl_ros::TrainerNode::defaultOutDir(), "/var/lib/robot/ros/cemrl_trainer");
  }
  EnvVar ros_home("ROS_HOME", nullptr);
  EXPECT_EQ(cemrl_ros::TrainerNode::defaultOutDir(), "/home/someone/.ros/cemrl_trainer");
}

}  // namespace
