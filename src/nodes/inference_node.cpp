#include "cemrl_ros/node_main.h"
#include "cemrl_ros/inference_node.h"

int main(int argc, char** argv) {
  return cemrl_ros::nodeMain<cemrl_ros::InferenceNode>(argc, argv, "inference");
}
