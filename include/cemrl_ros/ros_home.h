#pragma once

#include <string>

namespace cemrl_ros {

// The directory ROS keeps its files in, as roslaunch, rosbag and the ROS log do:
// $ROS_HOME when set and not empty, else $HOME/.ros, else /tmp/.ros (no home).
std::string rosHome();

}  // namespace cemrl_ros
