#pragma once

// trainer_node: learns CEMRL from live transitions and/or bag files and writes
// checkpoints that the inference and policy nodes hot-reload.
//
// Two ways to run: serving (~epochs 0, the default) subscribes ~transition_topics, adds
// bag data and live data as they come, updates every ~transitions_per_update and runs
// until shut down. Batch (~epochs N > 0, train_from_bag.launch) reads all bags into the
// replay buffer first, then runs N epochs of the config's update on it (each:
// reconstruction.max_steps ELBO steps, fewer with early stopping, then train.sac_steps
// SAC updates, evaluation and checkpoint by the config's schedule), logs each epoch with
// an ETA, writes and announces its final checkpoint and exits with status 0; status 1
// when no bag yields a transition, an update fails, or it is shut down early (it still
// writes a checkpoint of what it learned then).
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
//   ~epochs (int, 0)                  > 0: batch mode, this many epochs over the bags'
//                                     data, then exit (needs ~bags, no live topics;
//                                     ~transitions_per_update, ~min_transitions and
//                                     ~max_updates do not apply)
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
#include "cemrl_ros/wall_paced_diagnostics.h"
#include "cemrl_ros/SaveCheckpoint.h"
#include "cemrl_ros/Transition.h"
#include "cemrl_ros/transition_source.h"

namespace cemrl_ros {

class TrainerNode {
 public:
  TrainerNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  ~TrainerNode();

  // ~out_dir's default: $ROS_HOME/cemrl_trainer ($HOME/.ros/cemrl_trainer without it).
  static std::string defaultOutDir();

  // Serves until ROS shuts down; in batch mode until the batch is done. Returns the
  // process exit status.
  int run();

 private:
  void onTransition(const Transition::ConstPtr& msg, uint32_t source);
  void readBags();
  void trainLoop();
  // Batch mode (~epochs > 0): the whole job; sets exit_status_ and done_.
  void runBatch();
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
  int epochs_ = 0;  // > 0: batch mode
  double progress_period_ = 10.0;

  std::vector<ros::Subscriber> subs_;
  ros::Publisher checkpoint_pub_;
  ros::ServiceServer save_srv_;
  WallPacedDiagnostics diagnostics_;
  ros::WallTimer diag_timer_;  // wall clock: simulated time may race or stand still

  // Arriving transitions wait here until the training thread takes them, so that
  // collection never waits for an update.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<BufferEntry> staged_;
  bool save_requested_ = false;
  bool saved_ = false;
  std::string save_message_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> done_{false};  // batch mode: finished, exit_status_ holds the verdict
  std::atomic<int> exit_status_{0};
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
