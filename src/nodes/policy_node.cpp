#include "cemrl_ros/node_main.h"
#include "cemrl_ros/policy_node.h"

int main(int argc, char** argv) {
  return cemrl_ros::nodeMain<cemrl_ros::PolicyNode>(argc, argv, "policy");
}
