#pragma once

// The main() of every node executable (src/nodes/*.cpp): ROS init, the node class on
// the global and private handles, its run(), and a fatal error logged with the exit
// status 1.

#include <exception>
#include <type_traits>

#include <ros/ros.h>

namespace cemrl_ros {

// Node: constructed from (nh, private nh); run() serves until shutdown and returns void
// (exit status 0) or the exit status.
template <typename Node>
int nodeMain(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  // Outlives the node object, so that a fatal error is still logged after it is gone.
  ros::NodeHandle keep_alive;
  try {
    Node node(ros::NodeHandle(), ros::NodeHandle("~"));
    if constexpr (std::is_void_v<decltype(node.run())>) {
      node.run();
      return 0;
    } else {
      return node.run();
    }
  } catch (const std::exception& e) {
    ROS_FATAL_NAMED(name, "%s: %s", name, e.what());
    return 1;
  }
}

}  // namespace cemrl_ros
