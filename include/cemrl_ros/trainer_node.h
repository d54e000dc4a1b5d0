#pragma once

// trainer_node: learns CEMRL from live transitions and/or bag files and writes
// checkpoints that the inference and policy nodes hot-reload.
//
// Parameters (private):
//   ~config_file (string, required)   YAML config (env, encoder, decoder, reconstruction,
//                                     sac, train, eval sections), as for cemrl_train
//   ~out_dir (string, ~/.ros/cemrl_trainer)  checkpoint.ckpt, model.ckpt, progress.csv
//   ~resume (bool, false)             continue from out_dir's checkpoint and buffer
//   ~transition_topics (string list, [transition])  live sources, one per robot
//   ~bags (string list, [])           bag files read once at start
//   ~bag_topic (string, transition)   topic of the Transition messages in the bags
//   ~transitions_per_update (int, 4000)  new transitions between two updates
//   ~min_transitions (int, 1000)      transitions before the first update
//   ~max_updates (int, 0)             stop updating after this many (0: no limit)
//   ~progress_period (double, 10.0)   s between progress lines in the log
//   ~initial_checkpoint (bool, false) a fresh run writes and announces its untrained
//                                     model at start (a sampling policy's first data)
// Topics: subscribes each of ~transition_topics (cemrl_ros/Transition); publishes
//   `checkpoint` (cemrl_ros/CheckpointInfo, latched) after every checkpoint.
// Services: ~save_checkpoint (cemrl_ros/SaveCheckpoint).
// Diagnostics: updates, env steps, received / rejected / skipped transitions, corrupt bag
//   messages (refused before decoding, see bag_transition.h).

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include "cemrl/train/cemrl_trainer.h"
#include "cemrl_ros/SaveCheckpoint.h"
#include "cemrl_ros/Transition.h"
#include "cemrl_ros/transition_source.h"

namespace cemrl_ros {

class TrainerNode {
 public:
  TrainerNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  ~TrainerNode();

 private:
  void onTransition(const Transition::ConstPtr& msg, uint32_t source);
  void readBags();
  void trainLoop();
  void runUpdate();
  void announce();
  bool onSave(SaveCheckpoint::Request& req, SaveCheckpoint::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void stage(const Transition& msg, uint32_t source, const std::string& origin);

  ros::NodeHandle nh_, pnh_;
  cemrl::CemrlConfig config_;
  std::unique_ptr<cemrl::CemrlTrainer> trainer_;
  int obs_dim_ = 0, action_dim_ = 0;
  uint32_t session_ = 0;
  std::vector<std::string> bags_;
  std::string bag_topic_;
  int transitions_per_update_ = 4000;
  int min_transitions_ = 1000;
  int max_updates_ = 0;
  double progress_period_ = 10.0;

  std::vector<ros::Subscriber> subs_;
  ros::Publisher checkpoint_pub_;
  ros::ServiceServer save_srv_;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diag_timer_;

  // Arriving transitions wait here until the training thread takes them, so that
  // collection never waits for an update.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<BufferEntry> staged_;
  bool save_requested_ = false;
  bool saved_ = false;
  std::string save_message_;
  std::atomic<bool> stop_{false};
  std::thread thread_;

  std::atomic<uint64_t> received_{0}, rejected_{0}, skipped_{0};
  std::atomic<uint64_t> corrupt_{0};  // bag messages refused before decoding (also rejected)
  std::atomic<int> updates_{0};
  std::atomic<int> failed_updates_{0};
  std::atomic<uint64_t> env_steps_{0};
  std::atomic<double> last_update_seconds_{0.0};
  std::atomic<uint32_t> version_{0};
  uint64_t since_update_ = 0;
};

}  // namespace cemrl_ros
