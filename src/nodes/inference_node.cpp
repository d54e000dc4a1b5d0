#include "cemrl_ros/inference_node.h"

#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "inference");
  // Outlives the node object, so that a fatal error is still logged after it is gone.
  ros::NodeHandle keep_alive;
  try {
    cemrl_ros::InferenceNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("inference: %s", e.what());
    return 1;
  }
  return 0;
}
