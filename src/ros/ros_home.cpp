#include "cemrl_ros/ros_home.h"

#include <cstdlib>

namespace cemrl_ros {

std::string rosHome() {
  const char* ros_home = std::getenv("ROS_HOME");
  if (ros_home && *ros_home) return ros_home;
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : "/tmp") + "/.ros";
}

}  // namespace cemrl_ros
