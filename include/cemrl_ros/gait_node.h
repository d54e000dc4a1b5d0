#pragma once

#include <memory>

#include <ros/ros.h>

#include "cemrl/control/sine_gait.h"
#include "cemrl_ros/Transition.h"

namespace cemrl_ros {

// Answers every Transition with the open-loop SineGait's Action (same stamp, episode
// and step): the controller of the demo until a trained policy exists, and train.launch's
// data collector. Without ~phases it takes SineGait::defaultPhases for the action size of
// the transitions it gets, so it answers any robot; ~phases of another size is an error
// it logs instead of answering.
class GaitNode {
 public:
  GaitNode(ros::NodeHandle nh, const ros::NodeHandle& pnh);
  // Answers transitions on the global queue until ROS shuts down.
  void run() { ros::spin(); }

 private:
  void onTransition(const Transition::ConstPtr& msg);

  double frequency_, amplitude_;
  bool phases_given_;
  std::unique_ptr<cemrl::SineGait> gait_;
  ros::Publisher action_pub_;
  ros::Subscriber transition_sub_;
  Eigen::VectorXd action_;
};

}  // namespace cemrl_ros
