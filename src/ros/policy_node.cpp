#include "cemrl_ros/policy_node.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "cemrl/env/env_spec.h"
#include "cemrl/model/task_inference.h"

namespace cemrl_ros {

namespace {
constexpr const char* kLog = "policy";  // ros.cemrl_ros.policy, node and nodelet alike
}  // namespace

namespace {
double wallNow() { return ros::WallTime::now().toSec(); }
}  // namespace

// diagnostics_ is named after the private namespace: inside a nodelet manager
// ros::this_node would name the manager.
PolicyNode::PolicyNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh)
    : nh_(nh), pnh_(pnh), diagnostics_(nh_, pnh_, pnh_.getNamespace()) {
  settings_.deterministic = pnh_.param("deterministic", settings_.deterministic);
  settings_.belief_timeout = pnh_.param("belief_timeout", settings_.belief_timeout);
  settings_.ablation = pnh_.param("ablation", settings_.ablation);
  settings_.z_noise_std = pnh_.param("z_noise_std", settings_.z_noise_std);
  settings_.validate();
  stale_error_ticks_ = pnh_.param("stale_belief_error_ticks", 20);
  seed_ = static_cast<uint64_t>(pnh_.param("seed", 0));
  if (stale_error_ticks_ < 1) {
    throw std::invalid_argument("~stale_belief_error_ticks must be >= 1 (actions in a row)");
  }
  rng_.seed(seed_);
  pairing_ = std::make_unique<Pairing>(
      settings_.belief_timeout, [this](const Transition::ConstPtr& t, const Eigen::VectorXf& z,
                                       BeliefSource source, double received) {
        onAnswer(*t, z, source, received);
      });

  std::string urdf_xml;
  if (!nh_.getParam("robot_description", urdf_xml)) {
    ROS_WARN_NAMED(kLog, "policy: no robot_description parameter: publishing no effort commands");
  } else {
    urdf_ = std::make_unique<urdf::Model>();
    if (!urdf_->initString(urdf_xml)) {
      ROS_WARN_NAMED(
          kLog, "policy: robot_description is not a valid URDF: publishing no effort commands");
      urdf_.reset();
    }
  }

  ros::NodeHandle qnh(nh_);
  qnh.setCallbackQueue(&queue_);
  action_pub_ = nh_.advertise<Action>("action", 10);
  effort_pub_ = nh_.advertise<sensor_msgs::JointState>("effort_command", 10);
  diagnostics_.setHardwareID("cemrl_policy");
  diagnostics_.add("policy", this, &PolicyNode::diagnose);

  reloader_ = std::make_unique<ModelReloader>(
      nh_, pnh_, "policy",
      [this](std::unique_ptr<cemrl::CemrlModel> model, const std::string& path) {
        install(std::move(model), path);
      });
  reloader_->start();
  transition_sub_ = qnh.subscribe("transition", 100, &PolicyNode::onTransition, this,
                                  ros::TransportHints().tcpNoDelay());
  belief_sub_ =
      qnh.subscribe("belief", 100, &PolicyNode::onBelief, this, ros::TransportHints().tcpNoDelay());
  // Started from the settings in force (the private parameters), not from the .cfg's
  // defaults: updateConfig before setCallback, whose first call then changes nothing.
  ros::NodeHandle qpnh(pnh_);
  qpnh.setCallbackQueue(&queue_);
  reconfigure_ =
      std::make_unique<dynamic_reconfigure::Server<PolicyConfig>>(reconfigure_mutex_, qpnh);
  PolicyConfig current = PolicyConfig::__getDefault__();
  current.deterministic = settings_.deterministic;
  current.ablation = settings_.ablation;
  current.z_noise_std = settings_.z_noise_std;
  current.belief_timeout = settings_.belief_timeout;
  reconfigure_->updateConfig(current);
  reconfigure_->setCallback(
      [this](PolicyConfig& config, uint32_t level) { onReconfigure(config, level); });
  ROS_INFO_NAMED(kLog, "policy: %s actions, belief timeout %.3f s",
                 settings_.deterministic ? "deterministic" : "sampled", settings_.belief_timeout);
}

void PolicyNode::onReconfigure(PolicyConfig& config, uint32_t /*level*/) {
  PolicySettings requested;
  requested.deterministic = config.deterministic;
  requested.ablation = config.ablation;
  requested.z_noise_std = config.z_noise_std;
  requested.belief_timeout = config.belief_timeout;
  std::lock_guard<std::mutex> lock(model_mutex_);
  try {
    requested.validate();
    // Checked before anything changes, so that a refusal keeps every setting.
    cemrl::LatentAblationConfig ablation;
    if (model_) ablation = requested.ablationFor(model_->config().ablation, seed_);
    const bool ablation_changed = requested.ablation != settings_.ablation ||
                                  requested.z_noise_std != settings_.z_noise_std;
    const Settings before = settings_.describe();
    settings_ = requested;
    pairing_->setBeliefTimeout(settings_.belief_timeout);
    // A new ablation starts its noise stream again from ~seed; an unchanged one goes on.
    if (model_ && ablation_changed) ablation_ = cemrl::LatentAblation(ablation);
    const std::string change = reconfigured_.accepted(before, settings_.describe());
    if (!change.empty()) ROS_INFO_NAMED(kLog, "policy: reconfigured: %s", change.c_str());
  } catch (const std::invalid_argument& e) {
    reconfigured_.refused(e.what());
    ROS_ERROR_NAMED(kLog, "policy: reconfiguration refused, settings kept: %s", e.what());
  }
  config.deterministic = settings_.deterministic;
  config.ablation = settings_.ablation;
  config.z_noise_std = settings_.z_noise_std;
  config.belief_timeout = settings_.belief_timeout;
}

void PolicyNode::run(const NodeLoop& loop) {
  loop_ = loop;
  // The global queue carries /clock for ros::Time (diagnostics).
  ros::AsyncSpinner spinner(1);
  if (loop_.spin_global_queue) spinner.start();
  while (loop_.running()) {
    // Wake up for the next overdue belief, or at least every 0.1 s.
    double wait = 0.1;
    {
      std::lock_guard<std::mutex> lock(model_mutex_);
      if (const auto due = pairing_->nextDue()) wait = std::clamp(*due - wallNow(), 0.0, 0.1);
    }
    queue_.callAvailable(ros::WallDuration(wait));
    {
      std::lock_guard<std::mutex> lock(model_mutex_);
      pairing_->expire(wallNow());
    }
    diagnostics_.update();
  }
}

void PolicyNode::install(std::unique_ptr<cemrl::CemrlModel> model, const std::string& path) {
  const cemrl::CemrlConfig& config = model->config();
  const int obs = static_cast<int>(config.sac.obs_dim);
  const int act = static_cast<int>(config.sac.action_dim);
  const int K = config.encoder.num_classes;
  const int D = config.encoder.latent_dim;

  // The prior as the encoder gives it for an empty window (a learned prior is only
  // up to date after a forward pass), class 0.
  cemrl::TaskInference empty(model->encoder(), model->normalizer(), obs, act);
  const Eigen::VectorXf prior_z = empty.infer().means.segment(0, D);

  // Effort limits in actuator order: the joint names come from the model's own robot
  // (the URDF's joint map is alphabetical, not actuator order).
  std::vector<std::string> names;
  std::vector<double> limits;
  if (urdf_) {
    try {
      names = cemrl::EnvSpec::fromConfig(config.env).actuated_joints;
      for (const std::string& name : names) {
        const auto joint = urdf_->getJoint(name);
        if (!joint || !joint->limits || !(joint->limits->effort > 0)) {
          throw std::runtime_error("joint '" + name + "' has no effort limit in the URDF");
        }
        limits.push_back(joint->limits->effort);
      }
      if (static_cast<int>(limits.size()) != act) {
        throw std::runtime_error(std::to_string(limits.size()) + " actuated joints for " +
                                 std::to_string(act) + " actions");
      }
    } catch (const std::exception& e) {
      ROS_WARN_NAMED(kLog, "policy: %s: publishing no effort commands for '%s'", e.what(),
                     path.c_str());
      names.clear();
      limits.clear();
    }
  }

  std::unique_ptr<cemrl::CemrlModel> old;
  {
    std::lock_guard<std::mutex> lock(model_mutex_);
    // A model trained on an ablated z acts on the same ablation unless told otherwise;
    // under the lock, so that a reconfiguration cannot slip in between. Throws (and
    // installs nothing) for a model trained with the oracle.
    const cemrl::LatentAblationConfig ablation = settings_.ablationFor(config.ablation, seed_);
    old = std::move(model_);
    model_ = std::move(model);
    obs_dim_ = obs;
    action_dim_ = act;
    num_classes_ = K;
    latent_dim_ = D;
    model_version_ = model_->version;
    pairing_->setPrior(prior_z);
    obs_z_.resize(obs + D, 1);
    ablation_ = cemrl::LatentAblation(ablation);
    joint_names_ = names;
    effort_limits_ = limits;
    effort_msg_.name = names;
    effort_msg_.effort.assign(limits.size(), 0.0);
  }
  // `old` is freed here, outside the lock.
}

void PolicyNode::onTransition(const Transition::ConstPtr& msg) {
  const double received = wallNow();
  std::lock_guard<std::mutex> lock(model_mutex_);
  if (!model_) {
    ++no_model_;
    ROS_WARN_THROTTLE_NAMED(10.0, kLog,
                            "policy: no checkpoint loaded yet: no action for episode %u step "
                            "%u (%lu so far)",
                            msg->episode, msg->step, static_cast<unsigned long>(no_model_));
    return;
  }
  std::string reason;
  if (!transitionFromMsg(*msg, obs_dim_, action_dim_, input_, reason)) {
    last_rejected_ = &rejected_transitions_;
    if (rejected_transitions_.reject("transition: " + reason, received)) {
      ROS_WARN_NAMED(kLog,
                     "policy: rejected transition (episode %u step %u): %s; %lu rejected so far",
                     msg->episode, msg->step, reason.c_str(),
                     static_cast<unsigned long>(rejected_transitions_.total()));
    }
    return;
  }
  const PairingKey key{msg->header.stamp.toNSec(), msg->episode, static_cast<bool>(msg->reset),
                       msg->done || msg->truncated};
  // Nothing follows an episode's last state, so nothing waits for an answer.
  if (!pairing_->onTransition(msg, key, received)) ++finals_;
}

void PolicyNode::onBelief(const TaskBelief::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(model_mutex_);
  if (!model_) return;  // counted with the transitions
  std::string reason;
  if (!beliefFromMsg(*msg, num_classes_, latent_dim_, z_, reason)) {
    last_rejected_ = &rejected_beliefs_;
    if (rejected_beliefs_.reject("belief: " + reason, wallNow())) {
      ROS_WARN_NAMED(kLog, "policy: rejected belief (episode %u step %u): %s; %lu rejected so far",
                     msg->episode, msg->step, reason.c_str(),
                     static_cast<unsigned long>(rejected_beliefs_.total()));
    }
    return;
  }
  pairing_->onBelief(msg->header.stamp.toNSec(), msg->episode, z_);
}

void PolicyNode::onAnswer(const Transition& t, const Eigen::VectorXf& z, BeliefSource source,
                          double received) {
  if (source != BeliefSource::Own) {
    const bool last = source == BeliefSource::LastBelief;
    ++(last ? on_last_belief_ : on_prior_);
    ROS_WARN_THROTTLE_NAMED(5.0, kLog,
                            "policy: no belief for episode %u step %u within %.3f s: acting on "
                            "the %s",
                            t.episode, t.step, settings_.belief_timeout,
                            last ? "last belief" : "prior (class 0)");
  }
  ROS_DEBUG_NAMED(kLog, "policy: episode %u step %u answered on %s", t.episode, t.step,
                  source == BeliefSource::Own          ? "its own belief"
                  : source == BeliefSource::LastBelief ? "the last belief (timeout)"
                                                       : "the prior (no belief)");
  const uint64_t stale_run = pairing_->staleRun();
  period_stale_run_ = std::max(period_stale_run_, stale_run);
  if (stale_run > static_cast<uint64_t>(stale_error_ticks_)) {
    // A dead inference node leaves the robot on a task code that adapts to nothing:
    // worse than a late belief, and it does not end by itself.
    ROS_ERROR_THROTTLE_NAMED(5.0, kLog,
                             "policy: %lu actions in a row without a fresh belief (limit %d): is "
                             "inference_node running and publishing on belief?",
                             static_cast<unsigned long>(stale_run), stale_error_ticks_);
  }
  act(t, z, received);
}

void PolicyNode::act(const Transition& t, const Eigen::VectorXf& z, double received) {
  for (int i = 0; i < obs_dim_; ++i) obs_z_(i, 0) = static_cast<float>(t.next_state[i]);
  obs_z_.block(obs_dim_, 0, latent_dim_, 1) = z;
  ablation_.apply(obs_z_.block(obs_dim_, 0, latent_dim_, 1));
  const Eigen::MatrixXf& a = model_->sac().act(obs_z_, settings_.deterministic, rng_);

  action_msg_.header = t.header;
  action_msg_.episode = t.episode;
  action_msg_.step = t.step;
  action_msg_.action.resize(static_cast<size_t>(action_dim_));
  for (int i = 0; i < action_dim_; ++i) action_msg_.action[i] = a(i, 0);
  action_msg_.model_version = model_version_;
  action_pub_.publish(action_msg_);
  ++actions_;

  if (!effort_limits_.empty()) {
    effort_msg_.header.stamp = t.header.stamp;
    for (int i = 0; i < action_dim_; ++i) {
      effort_msg_.effort[i] = action_msg_.action[i] * effort_limits_[i];
    }
    effort_pub_.publish(effort_msg_);
    ++efforts_;
  }

  latency_.add(wallNow() - received);
}

void PolicyNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(model_mutex_);
  // Levels from this period's counts: a cumulative ratio would hide an outage that
  // begins after a long good run.
  const uint64_t fallbacks = on_last_belief_ + on_prior_;
  const uint64_t period_actions = actions_ - diag_actions_;
  const uint64_t period_fallbacks = fallbacks - diag_fallbacks_;
  const uint64_t period_rejected = rejected_transitions_.takePeriod() + rejected_beliefs_.takePeriod();
  diag_actions_ = actions_;
  diag_fallbacks_ = fallbacks;
  // The longest run of this period, so that an outage that ended between two reports
  // is still seen at ERROR once.
  const uint64_t stale_run = period_stale_run_;
  period_stale_run_ = pairing_->staleRun();
  if (!model_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 "no checkpoint loaded: publishing no actions");
  } else if (stale_run > static_cast<uint64_t>(stale_error_ticks_)) {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR,
                  "%s on a stale or prior belief for %lu actions in a row (limit %d): no "
                  "beliefs from inference",
                  pairing_->staleRun() > 0 ? "acting" : "acted",
                  static_cast<unsigned long>(stale_run),
                  stale_error_ticks_);
  } else if (period_fallbacks > 0) {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                  "%lu of %lu actions since the last report without their belief (late or "
                  "missing)",
                  static_cast<unsigned long>(period_fallbacks),
                  static_cast<unsigned long>(period_actions));
  } else if (period_rejected > 0) {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                  "%lu messages rejected since the last report",
                  static_cast<unsigned long>(period_rejected));
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "acting");
  }
  stat.add("actions", settings_.deterministic ? "deterministic" : "sampled");
  if (model_) stat.add("z ablation", ablation_.config().describe());
  reconfigured_.addDiagnostics(stat, settings_.describe());
  stat.add("actions published", actions_);
  stat.add("actions on the last belief (stale or missing)", on_last_belief_);
  stat.add("actions on the prior (no belief)", on_prior_);
  stat.add("actions in a row without a fresh belief", pairing_->staleRun());
  stat.add("late beliefs", pairing_->lateBeliefs());
  stat.add("final transitions (not answered)", finals_);
  stat.add("transitions rejected", rejected_transitions_.total());
  stat.add("beliefs rejected", rejected_beliefs_.total());
  stat.add("last rejection", last_rejected_ ? last_rejected_->last() : std::string("(none)"));
  stat.add("transitions without a model", no_model_);
  stat.add("effort commands published", efforts_);
  stat.add("effort commands",
           effort_limits_.empty() ? "off (no robot_description or limits)" : "on");
  reloader_->addDiagnostics(stat);
  stat.add("latency mean (ms)", latency_.meanMs());
  stat.add("latency max (ms)", latency_.maxMs());
  latency_.startPeriod();
}

}  // namespace cemrl_ros
