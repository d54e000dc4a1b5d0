#include <ros/ros.h>

#include "cemrl_ros/gait_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "gait");
  // Outlives the node object, so that a fatal error is still logged after it is gone.
  ros::NodeHandle keep_alive;
  try {
    cemrl_ros::GaitNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("gait: %s", e.what());
    return 1;
  }
  return 0;
}
