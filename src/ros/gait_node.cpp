#include "cemrl_ros/gait_node.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "cemrl_ros/Action.h"

namespace cemrl_ros {

namespace {
constexpr const char* kLog = "gait";  // ros.cemrl_ros.gait
}  // namespace

GaitNode::GaitNode(ros::NodeHandle nh, const ros::NodeHandle& pnh)
    : phases_given_(pnh.hasParam("phases")), diagnostics_(nh, pnh, pnh.getNamespace()) {
  // Built now even without ~phases, so that bad settings fail at start.
  gait_ = std::make_unique<cemrl::SineGait>(
      pnh.param("frequency", 4.0), pnh.param("amplitude", 0.6),
      phases_given_ ? pnh.param("phases", std::vector<double>{})
                    : cemrl::SineGait::defaultPhases(6));
  action_ = Eigen::VectorXd::Zero(gait_->actionDim());
  action_pub_ = nh.advertise<Action>("action", 10);
  transition_sub_ = nh.subscribe("transition", 10, &GaitNode::onTransition, this,
                                 ros::TransportHints().tcpNoDelay());

  diagnostics_.setHardwareID("cemrl_gait");
  diagnostics_.add("gait", this, &GaitNode::diagnose);
  // update() publishes once per ~diagnostic_period at most; the timer only asks often.
  diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(0.1),
                                          [this](const ros::WallTimerEvent&) { diagnostics_.update(); });

  // Started from the gait in force, not from the .cfg's defaults (see PolicyNode).
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<GaitConfig>>(reconfigure_mutex_, pnh);
  GaitConfig current = GaitConfig::__getDefault__();
  current.frequency = gait_->frequency();
  current.amplitude = gait_->amplitude();
  reconfigure_->updateConfig(current);
  reconfigure_->setCallback([this](GaitConfig& config, uint32_t level) { onReconfigure(config, level); });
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
    gait_ = std::make_unique<cemrl::SineGait>(gait_->frequency(), gait_->amplitude(),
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
  ++actions_;
}

void GaitNode::onReconfigure(GaitConfig& config, uint32_t /*level*/) {
  try {
    const Settings before = currentSettings();
    // SineGait checks the values; the phases stay. The sine keeps its time base (the
    // transitions' stamps), so a new frequency jumps to its own phase at once.
    gait_ = std::make_unique<cemrl::SineGait>(config.frequency, config.amplitude, gait_->phases());
    const std::string change = reconfigured_.accepted(before, currentSettings());
    if (!change.empty()) ROS_INFO_NAMED(kLog, "gait: reconfigured: %s", change.c_str());
  } catch (const std::invalid_argument& e) {
    reconfigured_.refused(e.what());
    ROS_ERROR_NAMED(kLog, "gait: reconfiguration refused, settings kept: %s", e.what());
  }
  config.frequency = gait_->frequency();
  config.amplitude = gait_->amplitude();
}

Settings GaitNode::currentSettings() const {
  return {{"frequency", formatValue(gait_->frequency(), "Hz")},
          {"amplitude", formatValue(gait_->amplitude())}};
}

void GaitNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "answering");
  stat.add("actions published", actions_);
  stat.add("joints", gait_->actionDim());
  reconfigured_.addDiagnostics(stat, currentSettings());
}

}  // namespace cemrl_ros
