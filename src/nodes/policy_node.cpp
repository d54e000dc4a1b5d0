#include "cemrl_ros/policy_node.h"

#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "policy");
  // Outlives the node object, so that a fatal error is still logged after it is gone.
  ros::NodeHandle keep_alive;
  try {
    cemrl_ros::PolicyNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("policy: %s", e.what());
    return 1;
  }
  return 0;
}
