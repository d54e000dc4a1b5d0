#pragma once

// inference_node: online task inference. For every Transition it publishes one
// TaskBelief with the transition's stamp, episode and step, from the encoder over the
// episode's last T transitions.
//
// Semantics, per transition k of an episode:
//   reset marker (step 0)  -> the window is cleared; belief = the prior (context 0)
//   any other transition   -> (s, a, r, s') is pushed, then the encoder runs; the belief
//                             is the one the policy acts on at next_state
// A transition of a new episode whose reset marker was lost also clears the window.
// Diverged transitions (their next_state is not a physics result) are answered but not
// pushed. Before a checkpoint is loaded nothing is published (no invented beliefs); the
// diagnostics say so.
//
// Subscribes
//   transition     (cemrl_ros/Transition)     wrong sizes / NaN: rejected and counted
//   checkpoint     (cemrl_ros/CheckpointInfo, latched)  hot reload (ModelReloader)
// Publishes
//   belief         (cemrl_ros/TaskBelief)     one per accepted transition
//   encoder_info   (cemrl_ros/EncoderInfo, latched)     K, D, T, dims, version, path;
//                                             again after every reload
//   /diagnostics   beliefs published, transitions rejected / dropped for want of a
//                  model, model version, reload counters, per-tick latency (mean, max)
// Services
//   ~load_checkpoint (cemrl_ros/LoadCheckpoint)  load a file now; a bad one is refused
//                                             and the node keeps its model
// Parameters
//   ~checkpoint         string  ""   checkpoint file to load at start ("": wait for the
//                                    checkpoint topic or ~load_checkpoint)
//   ~diagnostic_period  double  1.0  s between diagnostics (diagnostic_updater)
//
// Threads: ticks run on the thread that calls run() (a private callback queue); files
// are read and checked on ModelReloader's thread, and the new model is swapped in
// under a lock between two ticks (the window's transitions carry over).

#include <memory>
#include <mutex>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "cemrl/model/cemrl_model.h"
#include "cemrl/model/task_inference.h"
#include "cemrl_ros/wall_paced_diagnostics.h"
#include "cemrl_ros/EncoderInfo.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"
#include "cemrl_ros/belief_conversions.h"
#include "cemrl_ros/model_reloader.h"

#include "cemrl_ros/node_counters.h"
#include "cemrl_ros/node_loop.h"

namespace cemrl_ros {

class InferenceNode {
 public:
  InferenceNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  // Serves transitions until ROS shuts down or loop.stop is set.
  void run(const NodeLoop& loop = NodeLoop());

 private:
  void onTransition(const Transition::ConstPtr& msg);
  // ModelReloader's hand-over (on its thread).
  void install(std::unique_ptr<cemrl::CemrlModel> model, const std::string& path);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  ros::CallbackQueue queue_;  // transitions, served by run()
  ros::Subscriber transition_sub_;
  ros::Publisher belief_pub_, info_pub_;
  WallPacedDiagnostics diagnostics_;
  NodeLoop loop_;  // as given to run()

  // The model and everything that borrows from it; swapped by install().
  std::mutex model_mutex_;
  std::unique_ptr<cemrl::CemrlModel> model_;
  std::unique_ptr<cemrl::TaskInference> inference_;
  int obs_dim_ = 0, action_dim_ = 0;
  uint32_t model_version_ = 0;

  // Tick state (tick thread only).
  TransitionInput input_;
  TaskBelief belief_msg_;
  bool have_episode_ = false;
  uint32_t episode_ = 0;

  // Counters for diagnostics (since start), and latency over the diagnostics period.
  uint64_t published_ = 0, no_model_ = 0, lost_resets_ = 0;
  RejectCounter rejected_;  // transitions
  LatencyStats latency_;

  // Last: destroyed first, so that its thread stops before what it installs into.
  std::unique_ptr<ModelReloader> reloader_;
};

}  // namespace cemrl_ros
