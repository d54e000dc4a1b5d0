#include "cemrl_ros/trainer_node.h"

#include "cemrl_ros/ros_home.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "cemrl_ros/CheckpointInfo.h"
#include "cemrl_ros/bag_transition.h"
#include "cemrl_ros/string_list_param.h"

namespace cemrl_ros {

namespace {
// ros.cemrl_ros.trainer; the periodic buffer line on its own child logger.
constexpr const char* kLog = "trainer";
constexpr const char* kProgressLog = "trainer.progress";
}  // namespace

namespace {
// Transitions the trainer may fall behind by, per topic, before ROS drops any: about 5 s
// of two robots in lockstep, so that a stalled moment (a checkpoint write, a busy CPU)
// costs no data.
constexpr uint32_t kLiveQueue = 10000;
}  // namespace

std::string TrainerNode::defaultOutDir() { return rosHome() + "/cemrl_trainer"; }

TrainerNode::TrainerNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  std::string config_file;
  if (!pnh_.getParam("config_file", config_file) || config_file.empty()) {
    throw std::invalid_argument("~config_file is required (a YAML config as for cemrl_train)");
  }
  config_ = cemrl::CemrlConfig::fromFile(config_file);
  const std::string out_dir = pnh_.param<std::string>("out_dir", defaultOutDir());
  bags_ = stringListParam(pnh_, "bags", {});
  bag_topic_ = pnh_.param<std::string>("bag_topic", "transition");
  transitions_per_update_ = pnh_.param("transitions_per_update", 4000);
  min_transitions_ = pnh_.param("min_transitions", 1000);
  max_updates_ = pnh_.param("max_updates", 0);
  progress_period_ = pnh_.param("progress_period", 10.0);
  epochs_ = pnh_.param("epochs", 0);
  if (transitions_per_update_ < 1 || min_transitions_ < 1) {
    throw std::invalid_argument("~transitions_per_update and ~min_transitions must be >= 1");
  }
  if (epochs_ < 0) throw std::invalid_argument("~epochs must be >= 0 (0: serve, no batch)");
  // Separates this run's episodes from those of earlier runs in a resumed buffer.
  session_ = static_cast<uint32_t>(ros::WallTime::now().sec);

  trainer_ = std::make_unique<cemrl::CemrlTrainer>(config_, out_dir);
  if (pnh_.param("resume", false)) trainer_->resume();
  obs_dim_ = trainer_->buffer().obsDim();
  action_dim_ = trainer_->buffer().actionDim();
  env_steps_ = trainer_->model().env_steps;
  version_ = trainer_->model().version;

  checkpoint_pub_ = nh_.advertise<CheckpointInfo>("checkpoint", 1, true);
  save_srv_ = pnh_.advertiseService("save_checkpoint", &TrainerNode::onSave, this);
  const auto topics =
      stringListParam(pnh_, "transition_topics", epochs_ > 0 ? std::vector<std::string>{}
                                                             : std::vector<std::string>{"transition"});
  if (epochs_ > 0 && (!topics.empty() || bags_.empty())) {
    throw std::invalid_argument(
        "~epochs > 0 trains on bags alone: set ~bags and leave ~transition_topics empty");
  }
  for (size_t i = 0; i < topics.size(); ++i) {
    const uint32_t source = static_cast<uint32_t>(i + 1);
    subs_.push_back(nh_.subscribe<Transition>(
        topics[i], kLiveQueue, [this, source](const Transition::ConstPtr& m) { onTransition(m, source); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  }
  diagnostics_.setHardwareID("cemrl_trainer");
  diagnostics_.add("training", this, &TrainerNode::diagnose);
  // Paced by ~diagnostic_period (wall s); the timer only polls.
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) {
    diagnostics_.update();
  });
  if (epochs_ > 0) {
    ROS_INFO_NAMED(kLog, "trainer: batch of %d epochs on %zu bag(s), out %s", epochs_, bags_.size(),
                   out_dir.c_str());
  } else {
    ROS_INFO_NAMED(kLog,
                   "trainer: %zu live topic(s), %zu bag(s), update every %d transitions, out %s",
                   topics.size(), bags_.size(), transitions_per_update_, out_dir.c_str());
  }
  // A fresh run can publish its untrained model so that a sampling policy collects the
  // first data with it (what cemrl_train's first epoch does); otherwise the policy has
  // nothing to act on until the first update, which needs data it cannot collect.
  if (trainer_->model().version == 0 && pnh_.param("initial_checkpoint", false)) {
    trainer_->saveCheckpoint();
  }
  // A resumed run's checkpoint is there already: the other nodes can load it now.
  if (trainer_->model().version > 0) announce();
  thread_ = std::thread(&TrainerNode::trainLoop, this);
}

TrainerNode::~TrainerNode() {
  stop_ = true;
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void TrainerNode::stage(const Transition& msg, uint32_t source, const std::string& origin) {
  ++received_;
  BufferEntry entry;
  std::string reason;
  switch (toBufferEntry(msg, obs_dim_, action_dim_, episodeKey(session_, source, msg.episode),
                        entry, reason)) {
    case EntryStatus::Skipped:
      ++skipped_;
      return;
    case EntryStatus::Rejected:
      ++rejected_;
      ROS_WARN_THROTTLE_NAMED(
          5.0, kLog, "trainer: rejected a transition from %s: %s (%lu rejected)", origin.c_str(),
          reason.c_str(), static_cast<unsigned long>(rejected_));
      return;
    case EntryStatus::Ok:
      break;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  staged_.push_back(std::move(entry));
  wake_.notify_all();
}

void TrainerNode::onTransition(const Transition::ConstPtr& msg, uint32_t source) {
  stage(*msg, source, subs_.empty() ? "a topic" : "topic " + std::to_string(source));
}

void TrainerNode::readBags() {
  for (size_t i = 0; i < bags_.size(); ++i) {
    const uint32_t source = static_cast<uint32_t>(1000 + i);
    try {
      rosbag::Bag bag(bags_[i], rosbag::bagmode::Read);
      // `rosbag record /transition` stores "/transition", record.launch "transition".
      auto strip = [](const std::string& t) { return t.rfind('/', 0) == 0 ? t.substr(1) : t; };
      const std::string wanted = strip(bag_topic_);
      rosbag::View view(bag, [&](const rosbag::ConnectionInfo* c) {
        return strip(c->topic) == wanted;
      });
      if (view.size() == 0) {
        ROS_ERROR_NAMED(kLog, "trainer: bag '%s' has no messages on '%s'", bags_[i].c_str(),
                        bag_topic_.c_str());
        continue;
      }
      size_t count = 0, corrupt = 0;
      std::vector<uint8_t> scratch;
      Transition msg;
      std::string reason;
      for (const rosbag::MessageInstance& m : view) {
        const BagDecode verdict = decodeBagTransition(m, scratch, msg, reason);
        if (verdict == BagDecode::WrongType) {
          ROS_ERROR_NAMED(kLog, "trainer: bag '%s' topic '%s' holds %s", bags_[i].c_str(),
                          bag_topic_.c_str(), reason.c_str());
          break;
        }
        if (verdict == BagDecode::Corrupt) {
          // Counted and skipped: the messages around it may be good.
          ++received_;
          ++rejected_;
          ++corrupt_;
          ++corrupt;
          ROS_ERROR_THROTTLE_NAMED(
              5.0, kLog, "trainer: bag '%s': refused corrupt message %zu on '%s': %s",
              bags_[i].c_str(), count + corrupt, bag_topic_.c_str(), reason.c_str());
          continue;
        }
        stage(msg, source, "bag " + bags_[i]);
        ++count;
      }
      if (corrupt > 0) {
        ROS_ERROR_NAMED(kLog, "trainer: bag '%s': %zu corrupt message(s) refused", bags_[i].c_str(),
                        corrupt);
      }
      ROS_INFO_NAMED(kLog, "trainer: read %zu transitions from '%s'", count, bags_[i].c_str());
    } catch (const rosbag::BagException& e) {
      ROS_ERROR_NAMED(kLog, "trainer: cannot read bag '%s': %s", bags_[i].c_str(), e.what());
    } catch (const std::exception& e) {  // e.g. a corrupt message inside a valid bag
      ROS_ERROR_NAMED(kLog, "trainer: bag '%s' is damaged: %s", bags_[i].c_str(), e.what());
    }
  }
}

void TrainerNode::announce() {
  CheckpointInfo info;
  info.header.stamp = ros::Time::now();
  info.path = trainer_->modelPath();
  info.version = trainer_->model().version;
  info.env_steps = trainer_->model().env_steps;
  info.train_time = trainer_->model().train_time;
  version_ = info.version;
  checkpoint_pub_.publish(info);
}

void TrainerNode::runUpdate() {
  since_update_ = 0;
  try {
    const cemrl::EpochLog log = trainer_->update();
    ++updates_;
    last_update_seconds_ = log.epoch_seconds;
    if (log.epoch % config_.train.checkpoint_every == 0) announce();
    ROS_INFO_NAMED(
        kLog,
        "trainer: update %d | %lu env steps | elbo %.3f (%d steps) | q1 %.3f | alpha %.3f"
        " | eval %.1f | %.1f s",
        log.epoch, static_cast<unsigned long>(log.env_steps), log.reconstruction.train_loss,
        log.reconstruction.steps, log.sac.q1_loss, log.sac.alpha, log.eval_switch.mean_return,
        log.epoch_seconds);
  } catch (const std::exception& e) {
    // A failed update (no usable contexts yet, a full disk) must not end the node; the
    // last checkpoint stays what the other nodes use.
    ++failed_updates_;
    ROS_ERROR_NAMED(kLog, "trainer: update failed (%s); keeping the last checkpoint", e.what());
  }
}

int TrainerNode::run() {
  // Two threads: a save request waits for the training thread while transitions keep
  // arriving.
  ros::AsyncSpinner spinner(2);
  spinner.start();
  while (ros::ok() && !done_) ros::WallDuration(0.05).sleep();
  // The final checkpoint's announcement is queued for each subscriber; a moment of
  // spinning lets it leave before the process ends.
  if (done_ && ros::ok()) ros::WallDuration(0.5).sleep();
  spinner.stop();
  if (epochs_ == 0) return 0;
  if (!done_) {
    // Shut down from outside: the training thread saves what it has on its way out.
    stop_ = true;
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  return exit_status_;
}

namespace {
std::string duration(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%.1f s", seconds);
  }
  return text;
}
}  // namespace

void TrainerNode::runBatch() {
  auto finish = [this](int status) {
    exit_status_ = status;
    done_ = true;
  };
  std::vector<BufferEntry> batch;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    batch.swap(staged_);
  }
  uint64_t added = 0;
  for (const BufferEntry& e : batch) {
    try {
      trainer_->addTransition(e.episode, e.step, e.state, e.action, e.reward, e.next_state,
                              e.done, e.task_param, e.task_name);
      ++added;
    } catch (const std::exception& ex) {
      ++rejected_;
      ROS_WARN_THROTTLE_NAMED(5.0, kLog, "trainer: buffer refused a transition: %s", ex.what());
    }
  }
  batch.clear();
  env_steps_ = trainer_->model().env_steps;
  if (added == 0) {
    if (received_ == 0) {
      ROS_FATAL_NAMED(kLog,
                      "trainer: none of the %zu bag(s) could be read or had transitions on '%s' "
                      "(see the errors above): nothing to train on",
                      bags_.size(), bag_topic_.c_str());
    } else {
      ROS_FATAL_NAMED(kLog,
                      "trainer: none of the %lu transitions read from the bags fit the config "
                      "(%lu rejected, %lu reset markers or diverged; see the warnings above): "
                      "nothing to train on",
                      static_cast<unsigned long>(received_.load()),
                      static_cast<unsigned long>(rejected_.load()),
                      static_cast<unsigned long>(skipped_.load()));
    }
    finish(1);
    return;
  }
  if (static_cast<uint64_t>(trainer_->buffer().size()) < added) {
    ROS_WARN_NAMED(kLog,
                   "trainer: the replay buffer keeps %lu of the bags' %lu transitions "
                   "(train.buffer_capacity)",
                   static_cast<unsigned long>(trainer_->buffer().size()),
                   static_cast<unsigned long>(added));
  }
  ROS_INFO_NAMED(kLog,
                 "trainer: %lu transitions from %zu bag(s) in the buffer; %d epochs of up to %d "
                 "ELBO steps and %d SAC updates each",
                 static_cast<unsigned long>(added), bags_.size(), epochs_,
                 config_.reconstruction.max_steps, config_.train.sac_steps);

  const ros::WallTime start = ros::WallTime::now();
  cemrl::EpochLog log;
  bool saved = false;  // the last update wrote a checkpoint
  int done_epochs = 0;
  for (; done_epochs < epochs_ && !stop_ && ros::ok(); ++done_epochs) {
    try {
      log = trainer_->update();
    } catch (const std::exception& e) {
      ++failed_updates_;
      ROS_FATAL_NAMED(kLog, "trainer: epoch %d/%d failed: %s", done_epochs + 1, epochs_, e.what());
      finish(1);
      return;
    }
    ++updates_;
    last_update_seconds_ = log.epoch_seconds;
    saved = log.epoch % config_.train.checkpoint_every == 0;
    if (saved) announce();
    const double elapsed = (ros::WallTime::now() - start).toSec();
    const int left = epochs_ - done_epochs - 1;
    ROS_INFO_NAMED(kLog,
                   "trainer: epoch %d/%d (model epoch %d) | elbo %.3f (%d steps) | q1 %.3f | "
                   "alpha %.3f | %.1f s | elapsed %s | ETA %s",
                   done_epochs + 1, epochs_, log.epoch, log.reconstruction.train_loss,
                   log.reconstruction.steps, log.sac.q1_loss, log.sac.alpha, log.epoch_seconds,
                   duration(elapsed).c_str(), duration(elapsed / (done_epochs + 1) * left).c_str());
  }
  const bool complete = done_epochs == epochs_;
  try {
    if (!saved) trainer_->saveCheckpoint();
    if (ros::ok()) announce();
  } catch (const std::exception& e) {
    ROS_FATAL_NAMED(kLog, "trainer: writing the final checkpoint failed: %s", e.what());
    finish(1);
    return;
  }
  if (complete) {
    ROS_INFO_NAMED(kLog,
                   "trainer: done: %d epochs in %s; final checkpoint %s (version %u, epoch %d, %lu "
                   "env steps)",
                   epochs_, duration((ros::WallTime::now() - start).toSec()).c_str(),
                   trainer_->modelPath().c_str(), trainer_->model().version, trainer_->epoch(),
                   static_cast<unsigned long>(trainer_->model().env_steps));
  } else {
    ROS_WARN_NAMED(kLog, "trainer: stopped after %d of %d epochs; checkpoint of that state: %s",
                   done_epochs, epochs_, trainer_->modelPath().c_str());
  }
  finish(complete ? 0 : 1);
}

void TrainerNode::trainLoop() {
  readBags();
  if (epochs_ > 0) {
    runBatch();
    return;
  }
  std::vector<BufferEntry> batch;
  ros::WallTime last_progress = ros::WallTime::now();
  while (!stop_ && ros::ok()) {
    bool save_now = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(200));
      batch.swap(staged_);
      save_now = save_requested_;
    }
    for (const BufferEntry& e : batch) {
      try {
        trainer_->addTransition(e.episode, e.step, e.state, e.action, e.reward, e.next_state,
                                e.done, e.task_param, e.task_name);
        ++since_update_;
      } catch (const std::exception& ex) {
        ++rejected_;
        ROS_WARN_THROTTLE_NAMED(5.0, kLog, "trainer: buffer refused a transition: %s", ex.what());
      }
      // Checked per transition, so that a whole bag is not a single update.
      if (trainer_->buffer().size() >= min_transitions_ &&
          since_update_ >= static_cast<uint64_t>(transitions_per_update_) &&
          (max_updates_ == 0 || updates_ < max_updates_)) {
        runUpdate();
      }
    }
    batch.clear();
    env_steps_ = trainer_->model().env_steps;
    if (save_now) {
      std::string message;
      try {
        trainer_->saveCheckpoint();
        announce();
        message = "saved version " + std::to_string(trainer_->model().version);
      } catch (const std::exception& e) {
        message = std::string("save failed: ") + e.what();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      save_requested_ = false;
      saved_ = true;
      save_message_ = message;
      wake_.notify_all();
    }
    if ((ros::WallTime::now() - last_progress).toSec() > progress_period_) {
      last_progress = ros::WallTime::now();
      ROS_INFO_NAMED(
          kProgressLog, "trainer: %lu transitions in the buffer, %lu until the next update",
          static_cast<unsigned long>(trainer_->buffer().size()),
          static_cast<unsigned long>(std::max<int64_t>(
              0, std::max<int64_t>(
                     transitions_per_update_ - static_cast<int64_t>(since_update_),
                     min_transitions_ - static_cast<int64_t>(trainer_->buffer().size())))));
    }
  }
}

bool TrainerNode::onSave(SaveCheckpoint::Request& req, SaveCheckpoint::Response& res) {
  if (!req.path.empty()) {
    res.success = false;
    res.message = "the trainer writes to its ~out_dir only; call with an empty path";
    return true;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  save_requested_ = true;
  saved_ = false;
  wake_.notify_all();
  // The training thread saves after its current update.
  if (!wake_.wait_for(lock, std::chrono::seconds(600), [this] { return saved_; })) {
    res.success = false;
    res.message = "timed out waiting for the training thread";
    return true;
  }
  res.success = save_message_.rfind("saved", 0) == 0;
  res.message = save_message_;
  res.path = trainer_->modelPath();
  res.version = version_;
  return true;
}

void TrainerNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  if (rejected_ > 0 && rejected_ * 10 > received_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "many rejected transitions");
  } else {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%d updates", updates_.load());
  }
  stat.add("updates", updates_.load());
  stat.add("env steps", env_steps_.load());
  stat.add("checkpoint version", version_.load());
  stat.add("received transitions", received_.load());
  stat.add("rejected transitions", rejected_.load());
  stat.add("skipped (reset markers, diverged)", skipped_.load());
  stat.add("corrupt bag messages", corrupt_.load());
  stat.add("failed updates", failed_updates_.load());
  stat.add("last update (s)", last_update_seconds_.load());
}

}  // namespace cemrl_ros
