#pragma once

#include <atomic>

#include <ros/ros.h>

namespace cemrl_ros {

// How a node's serving loop is driven. As its own process (the default) the node spins
// the global callback queue itself: it carries /clock for ros::Time. Inside a nodelet
// manager the manager spins that queue (a second spinner on it is refused) and the loop
// also ends when the nodelet is unloaded.
struct NodeLoop {
  const std::atomic<bool>* stop = nullptr;  // set by the owner to end the loop
  bool spin_global_queue = true;

  bool running() const { return ros::ok() && !(stop && stop->load()); }
};

}  // namespace cemrl_ros
