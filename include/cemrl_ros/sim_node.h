#pragma once

#include <memory>
#include <optional>
#include <string>

#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include "cemrl/env/environment.h"
#include "cemrl_ros/wall_paced_diagnostics.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/ResetEpisode.h"
#include "cemrl_ros/SimConfig.h"
#include "cemrl_ros/SetTask.h"
#include "cemrl_ros/Transition.h"

#include "cemrl_ros/node_counters.h"
#include "cemrl_ros/node_loop.h"
#include "cemrl_ros/reconfigure_record.h"

namespace cemrl_ros {

// A tf frame prefix as "robot_1/" ("" for none) from "robot_1", "/robot_1/" or "".
std::string normalizeFramePrefix(const std::string& prefix);
// The sim's frame prefix: ~frame_prefix, else the nearest tf_prefix parameter (what
// robot_state_publisher reads), else none.
std::string framePrefixParam(const ros::NodeHandle& pnh);

// Runs one cemrl::Environment under ROS: publishes a Transition per control step plus
// joint states, tf, odom and /clock, and applies the Actions that answer them, either in
// lockstep (wait for the answer to each transition) or in real time (fixed rate,
// latest valid action). Live settings (dynamic_reconfigure, cfg/Sim.cfg, started from
// ~rate, ~action_timeout and env.trigger): rate, action timeout and the trigger.
class SimNode {
 public:
  SimNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  // Steps until ROS shuts down or loop.stop is set.
  void run(const NodeLoop& loop = NodeLoop());

 private:
  enum class Mode { Lockstep, RealTime };
  // A reset asked for by ~reset_episode, applied by the stepping loop.
  struct PendingReset {
    std::optional<cemrl::Task> task;  // none: draw one from the task set
  };

  void startEpisode(const std::optional<cemrl::Task>& task);
  void stepOnce(const Eigen::VectorXd& action);
  void publish(const cemrl::Transition& t);
  void runLockstep();
  void runRealTime();
  // Applies a reset requested by service, if any. True when one was applied.
  bool applyPendingReset();
  void logStatus(const cemrl::Transition& t);

  void onAction(const Action::ConstPtr& msg);
  bool onReset(ResetEpisode::Request& req, ResetEpisode::Response& res);
  bool onSetTask(SetTask::Request& req, SetTask::Response& res);
  bool onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  // Test hook (~fault_injection): NaN into the physics state before the next step.
  bool onInjectDivergence(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  // dynamic_reconfigure's request, served by the stepping loop: applied, or refused and
  // `config` set back to the settings in force.
  void onReconfigure(SimConfig& config, uint32_t level);
  void fillConfig(SimConfig& config) const;  // the settings in force
  Settings currentSettings() const;  // rate, action_timeout, trigger

  ros::NodeHandle nh_, pnh_;
  ros::CallbackQueue queue_;  // actions and services, served inside the stepping loop
  std::unique_ptr<cemrl::Environment> env_;

  Mode mode_ = Mode::RealTime;
  double rate_ = 20.0;
  double action_timeout_ = 0.5;
  double action_hold_ = 0.5;
  double startup_timeout_ = 10.0;
  uint64_t seed_ = 0;
  cemrl::TaskSplit split_ = cemrl::TaskSplit::Train;  // ~task_split, for tasks by index
  bool publish_clock_ = false;   // this sim publishes /clock
  bool sim_time_stamps_ = false;  // stamps are simulated time (else wall at start + sim)
  double status_period_ = 1.0;
  int state_decimation_ = 1;  // joint_states and tf every N-th step
  std::string world_frame_, base_frame_;  // base_frame_ with frame_prefix_
  std::string frame_prefix_;              // "" or "robot_1/"
  ros::Time time_origin_;

  ros::Publisher transition_pub_, joint_state_pub_, clock_pub_, odom_pub_;
  ros::Subscriber action_sub_;
  ros::ServiceServer reset_srv_, set_task_srv_, pause_srv_, inject_srv_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ReconfigureRecord reconfigured_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<SimConfig>> reconfigure_;
  WallPacedDiagnostics diagnostics_;
  NodeLoop loop_;  // as given to run()

  // The last published transition, which the next action must answer.
  ros::Time awaited_stamp_;
  bool awaited_answered_ = false;
  ros::Time final_stamp_;  // last transition of the previous episode
  Eigen::VectorXd action_;        // the action to apply next
  ros::WallTime action_received_;  // real-time mode: when action_ arrived
  bool have_action_ = false;
  Transition msg_;

  std::optional<PendingReset> pending_reset_;
  bool paused_ = false;
  bool inject_divergence_ = false;
  double episode_return_ = 0.0;
  ros::WallTime last_status_;

  // Counters for diagnostics (since start).
  uint64_t steps_ = 0, episodes_ = 0, diverged_ = 0;
  uint64_t timeouts_ = 0, late_ = 0, clipped_ = 0;
  RejectCounter invalid_;  // invalid actions
  uint64_t diag_steps_ = 0;
  double diag_sim_time_ = 0.0;
  ros::WallTime diag_wall_;
};

}  // namespace cemrl_ros
