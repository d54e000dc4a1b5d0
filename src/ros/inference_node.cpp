#include "cemrl_ros/inference_node.h"

#include <algorithm>
#include <utility>

namespace cemrl_ros {

namespace {
constexpr const char* kLog = "inference";  // ros.cemrl_ros.inference
}  // namespace

// diagnostics_ is named after the private namespace: inside a nodelet manager
// ros::this_node would name the manager.
InferenceNode::InferenceNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh)
    : nh_(nh), pnh_(pnh), diagnostics_(nh_, pnh_, pnh_.getNamespace()) {
  ros::NodeHandle qnh(nh_);
  qnh.setCallbackQueue(&queue_);
  belief_pub_ = nh_.advertise<TaskBelief>("belief", 100);
  info_pub_ = nh_.advertise<EncoderInfo>("encoder_info", 1, /*latch=*/true);
  diagnostics_.setHardwareID("cemrl_inference");
  diagnostics_.add("task inference", this, &InferenceNode::diagnose);

  reloader_ = std::make_unique<ModelReloader>(
      nh_, pnh_, "inference",
      [this](std::unique_ptr<cemrl::CemrlModel> model, const std::string& path) {
        install(std::move(model), path);
      });
  reloader_->start();
  // Subscribed last: a transition that arrives before the first model finds the node
  // ready to count it.
  transition_sub_ = qnh.subscribe("transition", 100, &InferenceNode::onTransition, this,
                                  ros::TransportHints().tcpNoDelay());
}

void InferenceNode::run(const NodeLoop& loop) {
  loop_ = loop;
  // The global queue carries /clock for ros::Time (diagnostics, encoder_info stamps).
  ros::AsyncSpinner spinner(1);
  if (loop_.spin_global_queue) spinner.start();
  while (loop_.running()) {
    queue_.callAvailable(ros::WallDuration(0.1));
    diagnostics_.update();
  }
}

void InferenceNode::install(std::unique_ptr<cemrl::CemrlModel> model, const std::string& path) {
  const cemrl::CemrlConfig& config = model->config();
  const int obs = static_cast<int>(config.sac.obs_dim);
  const int act = static_cast<int>(config.sac.action_dim);
  auto inference =
      std::make_unique<cemrl::TaskInference>(model->encoder(), model->normalizer(), obs, act);
  EncoderInfo info;
  info.header.stamp = ros::Time::now();
  info.num_classes = static_cast<uint32_t>(config.encoder.num_classes);
  info.latent_dim = static_cast<uint32_t>(config.encoder.latent_dim);
  info.context_length = static_cast<uint32_t>(config.encoder.context_length);
  info.obs_dim = static_cast<uint32_t>(obs);
  info.action_dim = static_cast<uint32_t>(act);
  info.model_version = model->version;
  info.checkpoint_path = path;
  info.env_steps = model->env_steps;
  info.train_time = model->train_time;

  std::unique_ptr<cemrl::CemrlModel> old_model;
  std::unique_ptr<cemrl::TaskInference> old_inference;
  {
    std::lock_guard<std::mutex> lock(model_mutex_);
    // Carry the running episode's context over, so that a reload does not throw the
    // belief back to the prior mid-episode. The dimensions are those of the old model
    // (ModelReloader refuses others); the new T may be shorter.
    if (inference_) {
      const cemrl::ContextWindow& w = inference_->window();
      const int keep = std::min(w.length(), inference->window().capacity());
      for (int k = w.capacity() - keep; k < w.capacity(); ++k) {
        const auto col = w.features().col(k);
        inference->observe(col.segment(0, obs), col.segment(obs, act), col[obs + act],
                           col.segment(obs + act + 1, obs));
      }
    }
    old_model = std::move(model_);
    old_inference = std::move(inference_);
    model_ = std::move(model);
    inference_ = std::move(inference);
    obs_dim_ = obs;
    action_dim_ = act;
    model_version_ = info.model_version;
  }
  // The old model is freed here, outside the lock (old_inference borrows from it and
  // goes first, in reverse declaration order).
  info_pub_.publish(info);
}

void InferenceNode::onTransition(const Transition::ConstPtr& msg) {
  const ros::WallTime start = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(model_mutex_);
  if (!inference_) {
    ++no_model_;
    ROS_WARN_THROTTLE_NAMED(10.0, kLog,
                            "inference: no checkpoint loaded yet: no belief for the "
                            "transition of episode %u step %u (%lu so far)",
                            msg->episode, msg->step, static_cast<unsigned long>(no_model_));
    return;
  }
  std::string reason;
  if (!transitionFromMsg(*msg, obs_dim_, action_dim_, input_, reason)) {
    if (rejected_.reject(reason, start.toSec())) {
      ROS_WARN_NAMED(
          kLog, "inference: rejected transition (episode %u step %u): %s; %lu rejected so far",
          msg->episode, msg->step, reason.c_str(), static_cast<unsigned long>(rejected_.total()));
    }
    return;
  }
  if (msg->reset) {
    inference_->reset();
  } else {
    if (have_episode_ && msg->episode != episode_) {
      // The reset marker of this episode never came: the old context must not leak in.
      ++lost_resets_;
      ROS_WARN_THROTTLE_NAMED(5.0, kLog,
                              "inference: episode %u began without a reset marker; context "
                              "cleared",
                              msg->episode);
      inference_->reset();
    }
    if (!msg->diverged) {
      inference_->observe(input_.state, input_.action, input_.reward, input_.next_state);
    }
  }
  have_episode_ = true;
  episode_ = msg->episode;

  const cemrl::Belief& belief = inference_->infer();
  belief_msg_.header = msg->header;
  belief_msg_.episode = msg->episode;
  belief_msg_.step = msg->step;
  belief_msg_.model_version = model_version_;
  toMsg(belief, belief_msg_);
  belief_pub_.publish(belief_msg_);
  ++published_;

  latency_.add((ros::WallTime::now() - start).toSec());
}

void InferenceNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  // Levels from this period's counts, so that a fault shows while it lasts.
  const uint64_t period_rejected = rejected_.takePeriod();
  if (!reloader_->haveModel()) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 "no checkpoint loaded: publishing no beliefs");
  } else if (period_rejected > 0) {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                  "%lu transitions rejected since the last report",
                  static_cast<unsigned long>(period_rejected));
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "inferring");
  }
  stat.add("beliefs published", published_);
  stat.add("transitions rejected", rejected_.total());
  stat.add("last rejection", rejected_.last());
  stat.add("transitions without a model", no_model_);
  stat.add("episodes without a reset marker", lost_resets_);
  reloader_->addDiagnostics(stat);
  // Per-tick latency (message in -> belief out) over this diagnostics period.
  stat.add("tick latency mean (ms)", latency_.meanMs());
  stat.add("tick latency max (ms)", latency_.maxMs());
  stat.add("tick latency max since start (ms)", latency_.maxEverMs());
  latency_.startPeriod();
}

}  // namespace cemrl_ros
