#include <ros/ros.h>

#include "cemrl_ros/trainer_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "trainer");
  // Outlives the node object, so that a fatal error is still logged after it is gone.
  ros::NodeHandle keep_alive;
  try {
    cemrl_ros::TrainerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    return node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("trainer: %s", e.what());
    return 1;
  }
  return 0;
}
