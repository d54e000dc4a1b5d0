#pragma once

// policy_node: the SAC policy pi(a | s, z). For every Transition that something follows
// (not done, not truncated) it pairs next_state with the TaskBelief of the same stamp and
// publishes one Action with that stamp, episode and step, and the same action as effort
// commands in N m.
//
// Pairing (BeliefPairing, belief_pairing.h): transition and belief may arrive in either
// order. A transition whose belief has not come within ~belief_timeout is answered
// anyway, on the last belief of the same episode, or on the prior mean of class 0 when
// there is none (a reset marker, or no belief yet this episode: the prior is then what
// the encoder would say). Such answers, and beliefs that come after them (late), are
// counted in the diagnostics. More than
// ~stale_belief_error_ticks such answers in a row (the inference node is down) turn
// the diagnostics to ERROR, with a ROS_ERROR line every 5 s while it lasts.
//
// Subscribes
//   transition       (cemrl_ros/Transition)   wrong sizes / NaN: rejected and counted
//   belief           (cemrl_ros/TaskBelief)   sizes other than the model's K, D: rejected
//                                             and counted
//   checkpoint       (cemrl_ros/CheckpointInfo, latched)  hot reload (ModelReloader)
// Publishes
//   action           (cemrl_ros/Action)       in [-1, 1]; model_version = checkpoint's
//   effort_command   (sensor_msgs/JointState) name + effort (N m) = action * the joint's
//                                             URDF effort limit, in actuator order;
//                                             not published without robot_description
//   /diagnostics     ERROR while (or, once, after) more than ~stale_belief_error_ticks
//                    actions in a row went out without a fresh belief; WARN for late or
//                    missing beliefs and rejected messages; counters: actions,
//                    fallbacks (last belief / prior), late beliefs, rejected
//                    transitions and beliefs, model version, reload counters, latency
// Services
//   ~load_checkpoint (cemrl_ros/LoadCheckpoint)  load a file now; a bad one is refused
//                                             and the node keeps its model
// Parameters
//   robot_description   string  (none)  URDF; joint effort limits (read at start)
//   ~checkpoint         string  ""      checkpoint file to load at start ("": wait)
//   ~deterministic      bool    true    true: tanh(mean), for deployment; false: sampled,
//                                       for data collection
//   ~seed               int     0       seed of the sampling noise (~deterministic false)
//   ~belief_timeout     double  0.1     s to wait for a transition's belief before acting
//                                       on the last one; keep it below the sim's
//                                       action_timeout (lockstep)
//   ~stale_belief_error_ticks  int  20   actions (ticks) in a row on a stale or prior
//                                       belief before the diagnostics go to ERROR (1 s
//                                       at the cheetah's 20 Hz); >= 1
//   ~ablation           string  checkpoint  what the policy sees of z (paper sec. 7.2):
//                                       checkpoint (the ablation the model was trained
//                                       with, usually none), none, noise (z + N(0, s^2)),
//                                       constant (z = 0); the published belief is not
//                                       changed
//   ~z_noise_std        double  5.0     s of the noise ablation (seeded by ~seed)
//   ~diagnostic_period  double  1.0     s between diagnostics (diagnostic_updater)
//
// Live settings (dynamic_reconfigure, cfg/Policy.cfg, started from the parameters
// above): deterministic, ablation, z_noise_std, belief_timeout. Each applies from the
// next action; a change is logged (ros.cemrl_ros.policy) and shown in the diagnostics;
// a refused request (PolicySettings::validate) leaves every setting as it was.
//
// Threads: ticks run on the thread that calls run(); checkpoints are read and checked on
// ModelReloader's thread and swapped in under a lock between two ticks.

#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <urdf/model.h>

#include "cemrl/model/cemrl_model.h"
#include "cemrl/model/latent_ablation.h"
#include "cemrl_ros/wall_paced_diagnostics.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/PolicyConfig.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"
#include "cemrl_ros/belief_conversions.h"
#include "cemrl_ros/belief_pairing.h"
#include "cemrl_ros/model_reloader.h"
#include "cemrl_ros/node_counters.h"
#include "cemrl_ros/policy_settings.h"
#include "cemrl_ros/reconfigure_record.h"

#include "cemrl_ros/node_loop.h"

namespace cemrl_ros {

class PolicyNode {
 public:
  PolicyNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  // Serves transitions and beliefs until ROS shuts down or loop.stop is set.
  void run(const NodeLoop& loop = NodeLoop());

 private:
  using Pairing = BeliefPairing<Transition::ConstPtr>;

  void onTransition(const Transition::ConstPtr& msg);
  void onBelief(const TaskBelief::ConstPtr& msg);
  // The pairing's answer to `t` (on its own belief or a fallback): counted, then act().
  // Model lock held.
  void onAnswer(const Transition& t, const Eigen::VectorXf& z, BeliefSource source,
                double received);
  // Publishes the action (and effort command) for `t` on `z`; `received` (wall s) for
  // the latency. Model lock held.
  void act(const Transition& t, const Eigen::VectorXf& z, double received);
  void install(std::unique_ptr<cemrl::CemrlModel> model, const std::string& path);
  // dynamic_reconfigure's request: applied, or refused and `config` set back to the
  // settings in force (what the server then publishes and answers).
  void onReconfigure(PolicyConfig& config, uint32_t level);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  ros::CallbackQueue queue_;  // transitions and beliefs, served by run()
  ros::Subscriber transition_sub_, belief_sub_;
  ros::Publisher action_pub_, effort_pub_;
  WallPacedDiagnostics diagnostics_;
  NodeLoop loop_;  // as given to run()

  // deterministic, ablation, z_noise_std, belief_timeout: under model_mutex_ once the
  // node runs (reconfigured on the run thread, read by install() on the reloader's).
  PolicySettings settings_;
  ReconfigureRecord reconfigured_;
  uint64_t seed_ = 0;  // of the sampling noise and of the noise ablation
  int stale_error_ticks_ = 20;
  std::mt19937_64 rng_;
  std::unique_ptr<urdf::Model> urdf_;  // null: no (valid) robot_description

  // The model and what depends on it; swapped by install() under model_mutex_, which
  // every tick holds.
  std::mutex model_mutex_;
  std::unique_ptr<cemrl::CemrlModel> model_;
  int obs_dim_ = 0, action_dim_ = 0, num_classes_ = 0, latent_dim_ = 0;
  uint32_t model_version_ = 0;
  Eigen::MatrixXf obs_z_;              // (O + D) x 1 policy input
  cemrl::LatentAblation ablation_{cemrl::LatentAblationConfig()};  // on obs_z_'s z
  std::vector<double> effort_limits_;  // N m per actuator; empty: no effort commands
  std::vector<std::string> joint_names_;

  // Pairing of transitions and beliefs (belief_pairing.h), under model_mutex_.
  std::unique_ptr<Pairing> pairing_;
  TransitionInput input_;
  Eigen::VectorXf z_;
  Action action_msg_;
  sensor_msgs::JointState effort_msg_;

  // Counters for diagnostics (since start); latency over the diagnostics period.
  uint64_t actions_ = 0, on_last_belief_ = 0, on_prior_ = 0;
  uint64_t finals_ = 0, no_model_ = 0, efforts_ = 0;
  RejectCounter rejected_transitions_, rejected_beliefs_;
  const RejectCounter* last_rejected_ = nullptr;  // the one that refused last
  uint64_t period_stale_run_ = 0;  // the longest run without a fresh belief this period
  uint64_t diag_actions_ = 0, diag_fallbacks_ = 0;  // at the last report
  LatencyStats latency_;

  // Serves ~set_parameters on queue_ (the run thread); its mutex also guards
  // updateConfig.
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PolicyConfig>> reconfigure_;

  // Last: destroyed first, so that its thread stops before what it installs into.
  std::unique_ptr<ModelReloader> reloader_;
};

}  // namespace cemrl_ros
