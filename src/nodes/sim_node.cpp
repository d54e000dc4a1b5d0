#include "cemrl_ros/node_main.h"
#include "cemrl_ros/sim_node.h"

int main(int argc, char** argv) {
  return cemrl_ros::nodeMain<cemrl_ros::SimNode>(argc, argv, "sim");
}
