#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "cemrl/model/cemrl_model.h"
#include "cemrl_ros/CheckpointInfo.h"
#include "cemrl_ros/LoadCheckpoint.h"

namespace cemrl_ros {

// Hot reload of CEMRL checkpoints, shared by the inference and policy nodes.
//
// Sources: the ~checkpoint parameter (loaded once, in start()), the latched `checkpoint`
// topic (cemrl_ros/CheckpointInfo, from the trainer) and the ~load_checkpoint service
// (cemrl_ros/LoadCheckpoint). The topic and the service are served by a thread of this
// class, so reading and checking a file never runs on the node's tick path; only the
// hand-over (install) does, which the node keeps to a pointer swap under its lock.
//
// A checkpoint is refused, with an error log, a counter and the reason in diagnostics,
// when the file is missing, truncated, corrupted (the checkpoint format's length and
// CRC checks), does not fit its own stored config, or has other dimensions than the
// first model this node loaded (observation, action, classes K, latent dim D: the graph
// around the node is built for those; restart the node to change them). The node then
// keeps the model it had. The context length T and the network widths may change.
class ModelReloader {
 public:
  // Hands a loaded, checked model to the node; runs on the loading thread (or in
  // start()). `path` is the file it came from.
  using Install =
      std::function<void(std::unique_ptr<cemrl::CemrlModel> model, const std::string& path)>;

  // `who` prefixes log messages ("inference", "policy").
  ModelReloader(const ros::NodeHandle& nh, const ros::NodeHandle& pnh, std::string who,
                Install install);
  ~ModelReloader();
  ModelReloader(const ModelReloader&) = delete;
  ModelReloader& operator=(const ModelReloader&) = delete;

  // Loads ~checkpoint if it is set (on the calling thread: the node is not ticking yet),
  // then starts serving the topic and the service.
  void start();

  // Loads `path` now on the calling thread; true when installed, else false with the
  // reason in `message`. Thread-safe: loads are serialised.
  bool load(const std::string& path, std::string& message);

  bool haveModel() const;
  uint32_t version() const;  // of the model in use; 0 for none
  // Reload counters and the last refusal, for the node's diagnostics.
  void addDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& stat) const;

 private:
  struct Dims {
    int obs = 0, action = 0, classes = 0, latent = 0;
    bool operator==(const Dims& o) const {
      return obs == o.obs && action == o.action && classes == o.classes && latent == o.latent;
    }
  };
  static Dims dimsOf(const cemrl::CemrlModel& model);
  static std::string describe(const Dims& d);

  void onCheckpoint(const CheckpointInfo::ConstPtr& msg);
  bool onLoad(LoadCheckpoint::Request& req, LoadCheckpoint::Response& res);

  ros::NodeHandle nh_, pnh_;
  std::string who_;
  Install install_;

  ros::CallbackQueue queue_;  // topic and service, on spinner_'s thread
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  ros::Subscriber checkpoint_sub_;
  ros::ServiceServer load_srv_;

  std::mutex load_mutex_;  // one load at a time, whatever its source
  mutable std::mutex state_mutex_;
  std::optional<Dims> dims_;  // fixed by the first model
  bool have_model_ = false;
  uint32_t version_ = 0;
  std::string path_;
  uint64_t loaded_ = 0, refused_ = 0;
  std::string last_refusal_;
  double last_load_seconds_ = 0.0;
};

}  // namespace cemrl_ros
