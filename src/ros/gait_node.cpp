#include "cemrl_ros/gait_node.h"

#include "cemrl_ros/Action.h"

namespace cemrl_ros {

namespace {
constexpr const char* kLog = "gait";  // ros.cemrl_ros.gait
}  // namespace

GaitNode::GaitNode(ros::NodeHandle nh, const ros::NodeHandle& pnh)
    : frequency_(pnh.param("frequency", 4.0)),
      amplitude_(pnh.param("amplitude", 0.6)),
      phases_given_(pnh.hasParam("phases")) {
  // Built now even without ~phases, so that bad settings fail at start.
  gait_ = std::make_unique<cemrl::SineGait>(
      frequency_, amplitude_,
      phases_given_ ? pnh.param("phases", std::vector<double>{})
                    : cemrl::SineGait::defaultPhases(6));
  action_ = Eigen::VectorXd::Zero(gait_->actionDim());
  action_pub_ = nh.advertise<Action>("action", 10);
  transition_sub_ = nh.subscribe("transition", 10, &GaitNode::onTransition, this,
                                 ros::TransportHints().tcpNoDelay());
}

void GaitNode::onTransition(const Transition::ConstPtr& msg) {
  if (msg->done || msg->truncated) return;  // nothing follows an episode's last step
  const int joints = static_cast<int>(msg->action.size());
  if (joints != gait_->actionDim()) {
    if (phases_given_ || joints == 0) {
      ROS_ERROR_THROTTLE_NAMED(5.0, kLog,
                               "gait: ~phases has %d entries but the robot's actions have %d; "
                               "not answering",
                               gait_->actionDim(), joints);
      return;
    }
    gait_ = std::make_unique<cemrl::SineGait>(frequency_, amplitude_,
                                              cemrl::SineGait::defaultPhases(joints));
    action_ = Eigen::VectorXd::Zero(joints);
    ROS_INFO_NAMED(kLog, "gait: %d joints, the default phases for them", joints);
  }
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
