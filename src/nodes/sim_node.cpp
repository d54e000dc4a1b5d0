#include <ros/ros.h>

#include "cemrl_ros/sim_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim");
  // Outlives the node object, so that a fatal error is still logged after it is gone.
  ros::NodeHandle keep_alive;
  try {
    cemrl_ros::SimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("sim: %s", e.what());
    return 1;
  }
  return 0;
}
