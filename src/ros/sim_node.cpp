#include "cemrl_ros/sim_node.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/master.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "cemrl_ros/msg_conversions.h"
#include "cemrl_ros/robot_description_check.h"
#include "cemrl_ros/yaml_params.h"

namespace cemrl_ros {

namespace {
// Loggers: ros.cemrl_ros.sim, and its status line on its own child logger so that a
// user can turn that off alone (`rosconsole set /sim ros.cemrl_ros.sim.status warn`).
// The same names in the node and the nodelet: ROS_*_NAMED fixes a call site's logger
// at its first use, so a per-instance name would be the first instance's for all.
constexpr const char* kLog = "sim";
constexpr const char* kStatusLog = "sim.status";
}  // namespace

std::string normalizeFramePrefix(const std::string& prefix) {
  std::string p = prefix;
  while (!p.empty() && p.front() == '/') p.erase(p.begin());
  while (!p.empty() && p.back() == '/') p.pop_back();
  return p.empty() ? p : p + "/";
}

std::string framePrefixParam(const ros::NodeHandle& pnh) {
  std::string prefix;
  if (pnh.getParam("frame_prefix", prefix)) return normalizeFramePrefix(prefix);
  // The old convention, which robot_state_publisher still follows: ~tf_prefix or the
  // nearest tf_prefix up the namespaces, so that both name the same frames.
  std::string key;
  if (pnh.searchParam("tf_prefix", key) && pnh.getParam(key, prefix)) {
    return normalizeFramePrefix(prefix);
  }
  return "";
}

namespace {
// Nodes other than this one that the master lists as publishers of /clock.
std::vector<std::string> otherClockPublishers() {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  std::vector<std::string> others;
  if (!ros::master::execute("getSystemState", args, result, payload, true)) return others;
  XmlRpc::XmlRpcValue& publishers = payload[0];
  // Indexed: XmlRpcValue's begin()/end() walk a struct's members, not an array.
  // NOLINTNEXTLINE(modernize-loop-convert)
  for (int i = 0; i < publishers.size(); ++i) {
    if (static_cast<std::string>(publishers[i][0]) != "/clock") continue;
    for (int j = 0; j < publishers[i][1].size(); ++j) {
      const std::string node = publishers[i][1][j];
      if (node != ros::this_node::getName()) others.push_back(node);
    }
  }
  return others;
}
}  // namespace

// diagnostics_ is named after the private namespace: inside a nodelet manager
// ros::this_node would name the manager.
SimNode::SimNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh)
    : nh_(nh), pnh_(pnh), diagnostics_(nh_, pnh_, pnh_.getNamespace()) {
  env_ = std::make_unique<cemrl::Environment>(
      cemrl::EnvConfig::fromYaml(configSection(pnh_, "env")));
  // Without a robot_description (the sim alone, no robot_state_publisher) nothing can
  // disagree with the config.
  std::string description_key;
  if (nh_.searchParam("robot_description", description_key)) {
    std::string urdf_xml;
    if (!nh_.getParam(description_key, urdf_xml)) {
      throw std::invalid_argument(description_key + " is set but is not a string (a URDF)");
    }
    checkRobotDescription(urdf_xml, env_->config().robot);
  }

  const std::string mode = pnh_.param<std::string>("mode", "realtime");
  if (mode == "lockstep") {
    mode_ = Mode::Lockstep;
  } else if (mode == "realtime") {
    mode_ = Mode::RealTime;
  } else {
    throw std::invalid_argument("~mode must be 'lockstep' or 'realtime', got '" + mode + "'");
  }
  rate_ = pnh_.param("rate", 1.0 / env_->dt());
  action_timeout_ = pnh_.param("action_timeout", 0.5);
  action_hold_ = pnh_.param("action_hold", 0.5);
  startup_timeout_ = pnh_.param("startup_timeout", 10.0);
  seed_ = static_cast<uint64_t>(pnh_.param("seed", 0));
  const std::string split = pnh_.param<std::string>("task_split", "train");
  if (split != "train" && split != "test") {
    throw std::invalid_argument("~task_split must be 'train' or 'test', got '" + split + "'");
  }
  split_ = split == "test" ? cemrl::TaskSplit::Test : cemrl::TaskSplit::Train;
  env_->setTaskSplit(split_);
  // Stamps: simulated time under /use_sim_time (or when this sim publishes /clock),
  // else simulated time laid onto the wall clock from the node's start.
  const bool use_sim_time = nh_.param("/use_sim_time", false);
  publish_clock_ = pnh_.param("publish_clock", use_sim_time);
  sim_time_stamps_ = use_sim_time || publish_clock_;
  status_period_ = pnh_.param("status_period", 1.0);
  state_decimation_ = pnh_.param("state_decimation", 1);
  if (state_decimation_ < 1) {
    throw std::invalid_argument("~state_decimation must be >= 1 (1: joint_states and tf every step)");
  }
  world_frame_ = pnh_.param<std::string>("world_frame", "world");
  frame_prefix_ = framePrefixParam(pnh_);
  base_frame_ = frame_prefix_ + pnh_.param<std::string>("base_frame", "base_link");
  if (world_frame_.empty() || world_frame_[0] == '/' || base_frame_.empty() || base_frame_[0] == '/') {
    throw std::invalid_argument("~world_frame and ~base_frame must be non-empty tf2 frame ids, "
                                "without a leading '/' (got '" + world_frame_ + "', '" +
                                base_frame_ + "')");
  }
  if (world_frame_ == base_frame_) {
    throw std::invalid_argument("~world_frame and the (prefixed) ~base_frame are both '" +
                                world_frame_ + "'");
  }
  if (!(rate_ > 0) || !(action_timeout_ > 0) || !(action_hold_ > 0)) {
    throw std::invalid_argument("~rate, ~action_timeout and ~action_hold must be > 0");
  }
  // Under /use_sim_time (or with ~publish_clock) the stamps are the simulated time
  // itself; otherwise simulated time is laid onto the wall clock from the node's start,
  // so tf and rosbag see plausible, still monotonic stamps.
  time_origin_ = sim_time_stamps_ ? ros::Time(0) : ros::Time(ros::WallTime::now().toSec());
  if (publish_clock_) {
    // One /clock per ROS graph: a second publisher makes every node's ros::Time jump
    // between two simulations' times. The first sim keeps it; this one stamps with its
    // own simulated time and publishes none.
    const std::vector<std::string> others = otherClockPublishers();
    if (!others.empty()) {
      publish_clock_ = false;
      std::string names;
      for (const std::string& n : others) names += (names.empty() ? "" : ", ") + n;
      ROS_WARN_NAMED(kLog,
                     "sim: /clock is already published by %s: not publishing it from "
                     "here (set publish_clock:=false on every robot but one); stamps are this "
                     "sim's own simulated time",
                     names.c_str());
    }
  }

  ros::NodeHandle qnh(nh_), qpnh(pnh_);
  qnh.setCallbackQueue(&queue_);
  qpnh.setCallbackQueue(&queue_);
  // Deep enough that a listener stalled for a moment (a trainer, rosbag) loses nothing:
  // the loop does not wait for it.
  transition_pub_ = nh_.advertise<Transition>("transition", 2000);
  joint_state_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  if (publish_clock_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  action_sub_ = qnh.subscribe("action", 10, &SimNode::onAction, this,
                              ros::TransportHints().tcpNoDelay());
  reset_srv_ = qpnh.advertiseService("reset_episode", &SimNode::onReset, this);
  set_task_srv_ = qpnh.advertiseService("set_task", &SimNode::onSetTask, this);
  pause_srv_ = qpnh.advertiseService("pause", &SimNode::onPause, this);
  // Off by default: a running robot must not offer a service that breaks its physics.
  if (pnh_.param("fault_injection", false)) {
    inject_srv_ = qpnh.advertiseService("inject_divergence", &SimNode::onInjectDivergence, this);
    ROS_WARN_NAMED(kLog, "sim: fault injection enabled (~inject_divergence); for tests only");
  }

  // Ground truth of the torso for tools that take odometry (REP 105: the pose in the tf
  // parent frame, the twist in the base frame).
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  // Started from the settings in force (~rate, ~action_timeout, env.trigger), not from
  // the .cfg's defaults: updateConfig before setCallback, whose first call then changes
  // nothing. Served on queue_, by the stepping loop, between two steps.
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<SimConfig>>(reconfigure_mutex_, qpnh);
  SimConfig current = SimConfig::__getDefault__();
  fillConfig(current);
  reconfigure_->updateConfig(current);
  reconfigure_->setCallback([this](SimConfig& config, uint32_t level) { onReconfigure(config, level); });

  diagnostics_.setHardwareID("cemrl_sim/" + env_->config().robot);
  diagnostics_.add("simulation", this, &SimNode::diagnose);
  action_ = Eigen::VectorXd::Zero(env_->actionDim());

  std::string families;
  for (const cemrl::TaskFamily f : env_->config().tasks.baseTasks()) {
    families += (families.empty() ? "" : "+") + cemrl::toString(f);
  }
  ROS_INFO_NAMED(kLog, "sim: %s, %s mode, tasks %s, trigger %s, %d steps/episode, dt %.3f s",
                 env_->config().robot.c_str(), mode.c_str(), families.c_str(),
                 cemrl::toString(env_->config().trigger.mode).c_str(),
                 env_->config().episode_length, env_->dt());
}

void SimNode::run(const NodeLoop& loop) {
  loop_ = loop;
  // The global queue carries /clock for ros::Time and the diagnostics; ours is served
  // by the stepping loop itself.
  ros::AsyncSpinner spinner(1);
  if (loop_.spin_global_queue) spinner.start();
  if (mode_ == Mode::Lockstep) {
    // The first transition is only worth publishing once someone can answer it.
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(startup_timeout_);
    while (loop_.running() && ros::WallTime::now() < give_up &&
           (transition_pub_.getNumSubscribers() == 0 || action_sub_.getNumPublishers() == 0)) {
      queue_.callAvailable(ros::WallDuration(0.05));
    }
  }
  diag_wall_ = last_status_ = ros::WallTime::now();
  startEpisode(std::nullopt);
  if (mode_ == Mode::Lockstep) {
    runLockstep();
  } else {
    runRealTime();
  }
}

void SimNode::startEpisode(const std::optional<cemrl::Task>& task) {
  const cemrl::Transition& t = env_->reset(seed_ + episodes_, task);
  ++episodes_;
  episode_return_ = 0.0;
  ROS_DEBUG_NAMED(kLog, "sim: episode %lu starts: %s%s", static_cast<unsigned long>(episodes_),
                  env_->currentTask().describe().c_str(), task ? " (commanded)" : "");
  publish(t);
}

void SimNode::stepOnce(const Eigen::VectorXd& action) {
  if (inject_divergence_) {
    inject_divergence_ = false;
    env_->sim().data()->qvel[0] = std::nan("");
  }
  const cemrl::Transition& t = env_->step(action);
  ++steps_;
  clipped_ += env_->lastClippedCount();
  episode_return_ += t.reward;
  publish(t);
  logStatus(t);
  if (t.diverged) {
    ++diverged_;
    ROS_WARN_NAMED(kLog, "sim: physics diverged in episode %lu at step %d; starting a new episode",
                   static_cast<unsigned long>(t.episode), t.step);
  }
  if (env_->episodeOver()) {
    final_stamp_ = awaited_stamp_;
    ROS_INFO_NAMED(kLog, "sim: episode %lu ended after %d steps, return %.1f",
                   static_cast<unsigned long>(t.episode), t.step, episode_return_);
    startEpisode(std::nullopt);
  }
}

void SimNode::publish(const cemrl::Transition& t) {
  const ros::Time stamp = time_origin_ + ros::Duration(t.time);
  if (publish_clock_) {
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);
  }
  toMsg(t, msg_);
  msg_.header.stamp = stamp;
  msg_.header.frame_id = world_frame_;
  transition_pub_.publish(msg_);
  awaited_stamp_ = stamp;
  awaited_answered_ = false;

  // joint_states and tf are for viewers and effort interfaces, not for learning: in
  // lockstep at thousands of steps/s every one of them wakes robot_state_publisher, so
  // they can be thinned (the first step of an episode is always published).
  if (t.step % state_decimation_ != 0) return;
  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  js.header.frame_id = base_frame_;  // which robot: the joint names are the URDF's, unprefixed
  for (const cemrl::JointState& joint : env_->jointStates()) {
    js.name.push_back(joint.name);
    js.position.push_back(joint.position);
    js.velocity.push_back(joint.velocity);
    js.effort.push_back(joint.effort);  // motor torque (N m)
  }
  joint_state_pub_.publish(js);

  const cemrl::BodyPose base = env_->basePose();
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = world_frame_;
  tf.child_frame_id = base_frame_;
  tf.transform.translation.x = base.position[0];
  tf.transform.translation.y = base.position[1];
  tf.transform.translation.z = base.position[2];
  tf.transform.rotation.w = base.orientation[0];
  tf.transform.rotation.x = base.orientation[1];
  tf.transform.rotation.y = base.orientation[2];
  tf.transform.rotation.z = base.orientation[3];
  tf_broadcaster_.sendTransform(tf);

  if (odom_pub_.getNumSubscribers() == 0) return;  // built only for someone
  const cemrl::BodyVelocity velocity = env_->baseVelocity();
  nav_msgs::Odometry odom;
  odom.header = tf.header;
  odom.child_frame_id = base_frame_;
  odom.pose.pose.position.x = base.position[0];
  odom.pose.pose.position.y = base.position[1];
  odom.pose.pose.position.z = base.position[2];
  odom.pose.pose.orientation = tf.transform.rotation;
  odom.twist.twist.linear.x = velocity.linear[0];
  odom.twist.twist.linear.y = velocity.linear[1];
  odom.twist.twist.linear.z = velocity.linear[2];
  odom.twist.twist.angular.x = velocity.angular[0];
  odom.twist.twist.angular.y = velocity.angular[1];
  odom.twist.twist.angular.z = velocity.angular[2];
  // Covariances stay zero: simulated ground truth, known exactly.
  odom_pub_.publish(odom);
}

bool SimNode::applyPendingReset() {
  if (!pending_reset_) return false;
  const PendingReset reset = *pending_reset_;
  pending_reset_.reset();
  startEpisode(reset.task);
  return true;
}

void SimNode::runLockstep() {
  while (loop_.running()) {
    diagnostics_.update();
    if (applyPendingReset()) continue;
    if (paused_) {
      queue_.callAvailable(ros::WallDuration(0.05));
      continue;
    }
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(action_timeout_);
    while (!awaited_answered_ && !pending_reset_ && !paused_ && loop_.running()) {
      const ros::WallDuration left = deadline - ros::WallTime::now();
      if (left <= ros::WallDuration(0)) break;
      queue_.callAvailable(left);
    }
    if (pending_reset_ || paused_ || !loop_.running()) continue;
    if (!awaited_answered_) {
      ++timeouts_;
      ROS_WARN_THROTTLE_NAMED(
          5.0, kLog, "sim: no action for step %u within %.2f s: applying zeros (%lu so far)",
          msg_.step, action_timeout_, static_cast<unsigned long>(timeouts_));
      action_.setZero();
    }
    stepOnce(action_);
  }
}

void SimNode::runRealTime() {
  double loop_rate = rate_;
  ros::WallRate rate(loop_rate);
  while (loop_.running()) {
    queue_.callAvailable();
    if (rate_ != loop_rate) {  // reconfigured
      loop_rate = rate_;
      rate = ros::WallRate(loop_rate);
    }
    diagnostics_.update();
    if (applyPendingReset() || paused_) {
      rate.sleep();
      continue;
    }
    // Hold the latest valid action for a while; after that a silent controller gets
    // zeros, like a robot whose command stream stopped.
    if (!have_action_ || ros::WallTime::now() - action_received_ > ros::WallDuration(action_hold_)) {
      if (have_action_) ++timeouts_;
      action_.setZero();
      have_action_ = false;
    }
    stepOnce(action_);
    rate.sleep();
  }
}

void SimNode::logStatus(const cemrl::Transition& t) {
  if (status_period_ <= 0) return;
  const ros::WallTime now = ros::WallTime::now();
  if ((now - last_status_).toSec() < status_period_) return;
  last_status_ = now;
  const bool velocity = t.task.family == cemrl::TaskFamily::GoalVelocity;
  std::string task = t.task.name();  // "goal velocity", "rollover", "stand up", ...
  std::replace(task.begin(), task.end(), '_', ' ');
  ROS_INFO_NAMED(
      kStatusLog,
      "episode %lu step %4d | %s %+.2f%s | velocity %+.2f m/s | reward %+.3f | return %.1f",
      static_cast<unsigned long>(t.episode), t.step, task.c_str(),
      t.task.params.empty() ? 0.0 : t.task.params[0], velocity ? " m/s" : "", t.forward_velocity,
      t.reward, episode_return_);
}

void SimNode::onAction(const Action::ConstPtr& msg) {
  Eigen::VectorXd action;
  std::string reason;
  if (!actionFromMsg(*msg, env_->actionDim(), action, reason)) {
    if (invalid_.reject(reason, ros::WallTime::now().toSec())) {
      ROS_WARN_NAMED(kLog, "sim: rejected action (%s); %lu rejected so far", reason.c_str(),
                     static_cast<unsigned long>(invalid_.total()));
    }
    return;
  }
  if (mode_ == Mode::Lockstep) {
    // Only the answer to the transition just published counts; anything else is late,
    // except answers to an episode's last transition, which nothing waits for.
    if (msg->header.stamp == final_stamp_) return;
    if (msg->header.stamp != awaited_stamp_ || awaited_answered_) {
      ++late_;
      ROS_DEBUG_NAMED(kLog, "sim: late or duplicate action for stamp %.3f (awaiting %.3f%s)",
                      msg->header.stamp.toSec(), awaited_stamp_.toSec(),
                      awaited_answered_ ? ", answered" : "");
      return;
    }
    awaited_answered_ = true;
  }
  action_ = action;
  action_received_ = ros::WallTime::now();
  have_action_ = true;
}

bool SimNode::onReset(ResetEpisode::Request& req, ResetEpisode::Response& res) {
  try {
    std::optional<cemrl::Task> task;
    std::string warning;
    if (req.use_task) {
      CommandedTask commanded = taskFromCommand(req.task, env_->taskSet(), split_,
                                                env_->config().tasks.family, req.out_of_range_ok);
      env_->checkTaskFits(commanded.task);
      task = std::move(commanded.task);
      warning = std::move(commanded.warning);
    }
    pending_reset_ = PendingReset{task};
    res.success = true;
    res.episode = static_cast<uint32_t>(episodes_ + 1);
    res.message = "episode " + std::to_string(res.episode) + " starts with " +
                  (task ? task->describe() : std::string("a drawn task"));
    if (!warning.empty()) {
      res.message += "; " + warning;
      ROS_WARN_NAMED(kLog, "sim: %s", res.message.c_str());
    }
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN_NAMED(kLog, "sim: reset_episode refused: %s", e.what());
  }
  return true;
}

bool SimNode::onSetTask(SetTask::Request& req, SetTask::Response& res) {
  try {
    const CommandedTask commanded = taskFromCommand(
        req.task, env_->taskSet(), split_, env_->config().tasks.family, req.out_of_range_ok);
    env_->setTask(commanded.task);
    res.success = true;
    res.message = "task " + commanded.task.describe() + " applies from the next step";
    if (commanded.warning.empty()) {
      ROS_INFO_NAMED(kLog, "sim: %s", res.message.c_str());
    } else {
      res.message += "; " + commanded.warning;
      ROS_WARN_NAMED(kLog, "sim: %s", res.message.c_str());
    }
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN_NAMED(kLog, "sim: set_task refused: %s", e.what());
  }
  return true;
}

bool SimNode::onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  paused_ = req.data;
  ROS_DEBUG_NAMED(kLog, "sim: %s", paused_ ? "paused" : "resumed");
  res.success = true;
  res.message = paused_ ? "paused" : "running";
  return true;
}

bool SimNode::onInjectDivergence(std_srvs::Trigger::Request& /*req*/,
                                 std_srvs::Trigger::Response& res) {
  inject_divergence_ = true;
  res.success = true;
  res.message = "NaN goes into the physics state before the next step";
  return true;
}

void SimNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const ros::WallTime now = ros::WallTime::now();
  const double wall = (now - diag_wall_).toSec();
  const double rate = wall > 0 ? (steps_ - diag_steps_) / wall : 0.0;
  const double rtf = wall > 0 ? (env_->time() - diag_sim_time_) / wall : 0.0;
  diag_wall_ = now;
  diag_steps_ = steps_;
  diag_sim_time_ = env_->time();
  if (paused_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "paused");
  } else if (mode_ == Mode::RealTime && rate < 0.8 * rate_) {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "stepping at %.1f Hz, below %.1f Hz",
                  rate, rate_);
  } else if (timeouts_ + invalid_.total() > 0 && rate > 0 &&
             (timeouts_ + invalid_.total()) * 10 > steps_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "many missing or invalid actions");
  } else {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "stepping at %.1f Hz", rate);
  }
  stat.add("mode", mode_ == Mode::Lockstep ? "lockstep" : "realtime");
  stat.add("stamps", sim_time_stamps_ ? "simulated time" : "wall clock at start + simulated time");
  stat.add("publishes /clock", publish_clock_ ? "yes" : "no");
  stat.add("tf", world_frame_ + " -> " + base_frame_);
  stat.add("step rate (Hz)", rate);
  stat.add("real-time factor", rtf);
  stat.add("steps", steps_);
  stat.add("episodes", episodes_);
  stat.add("diverged episodes", diverged_);
  stat.add("missing actions (timeout / stale)", timeouts_);
  stat.add("late actions", late_);
  stat.add("invalid actions (rejected)", invalid_.total());
  stat.add("last rejection", invalid_.last());
  stat.add("clipped action entries", clipped_);
  stat.add("task", env_->currentTask().describe());
  reconfigured_.addDiagnostics(stat, currentSettings());
}

void SimNode::fillConfig(SimConfig& c) const {
  const cemrl::TriggerConfig& trigger = env_->config().trigger;
  c.rate = rate_;
  c.action_timeout = action_timeout_;
  c.trigger_mode = cemrl::toString(trigger.mode);
  c.min_interval_steps = trigger.min_interval_steps;
  c.max_interval_steps = trigger.max_interval_steps;
  c.landmark_spacing = trigger.landmark_spacing;
  c.landmark_jitter = trigger.landmark_jitter;
}

Settings SimNode::currentSettings() const {
  return {{"rate", formatValue(rate_, "Hz")},
          {"action_timeout", formatValue(action_timeout_, "s")},
          {"trigger", env_->config().trigger.describe()}};
}

void SimNode::onReconfigure(SimConfig& config, uint32_t /*level*/) {
  try {
    cemrl::TriggerConfig trigger = env_->config().trigger;  // first_landmark stays
    try {
      trigger.mode = cemrl::triggerModeFromString(config.trigger_mode);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("trigger_mode: ") + e.what());
    }
    trigger.min_interval_steps = config.min_interval_steps;
    trigger.max_interval_steps = config.max_interval_steps;
    trigger.landmark_spacing = config.landmark_spacing;
    trigger.landmark_jitter = config.landmark_jitter;
    if (!(config.rate > 0) || !(config.action_timeout > 0)) {
      throw std::invalid_argument("rate and action_timeout must be > 0");
    }
    const Settings before = currentSettings();
    // Only a changed trigger is set: setting it draws the next change anew, which a
    // change of the rate alone must not do.
    if (!(trigger == env_->config().trigger)) env_->setTrigger(trigger);
    rate_ = config.rate;
    action_timeout_ = config.action_timeout;
    const std::string change = reconfigured_.accepted(before, currentSettings());
    if (!change.empty()) ROS_INFO_NAMED(kLog, "sim: reconfigured: %s", change.c_str());
  } catch (const std::invalid_argument& e) {
    reconfigured_.refused(e.what());
    ROS_ERROR_NAMED(kLog, "sim: reconfiguration refused, settings kept: %s", e.what());
  }
  fillConfig(config);
}

}  // namespace cemrl_ros
