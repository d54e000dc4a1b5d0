#include "cemrl_ros/gait_node.h"

#include "cemrl_ros/Action.h"

namespace cemrl_ros {

GaitNode::GaitNode(ros::NodeHandle nh, const ros::NodeHandle& pnh) {
  // Defaults from a grid search on the half-cheetah (frequency, amplitude, phases): a
  // bound with the front leg a quarter cycle behind the back leg, about 1.6 m/s.
  const double q = M_PI / 2;
  const std::vector<double> default_phases = {0.0, 0.0, 0.0, q, q, q};
  gait_ = std::make_unique<cemrl::SineGait>(pnh.param("frequency", 4.0),
                                            pnh.param("amplitude", 0.6),
                                            pnh.param("phases", default_phases));
  action_ = Eigen::VectorXd::Zero(gait_->actionDim());
  action_pub_ = nh.advertise<Action>("action", 10);
  transition_sub_ = nh.subscribe("transition", 10, &GaitNode::onTransition, this,
                                 ros::TransportHints().tcpNoDelay());
}

void GaitNode::onTransition(const Transition::ConstPtr& msg) {
  if (msg->done || msg->truncated) return;  // nothing follows an episode's last step
  gait_->action(msg->header.stamp.toSec(), action_);
  Action out;
  out.header = msg->header;
  out.episode = msg->episode;
  out.step = msg->step;
  out.action.assign(action_.data(), action_.data() + action_.size());
  out.model_version = 0;
  action_pub_.publish(out);
}

}  // namespace cemrl_ros
