#pragma once

#include <memory>

#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include "cemrl/control/sine_gait.h"
#include "cemrl_ros/GaitConfig.h"
#include "cemrl_ros/Transition.h"
#include "cemrl_ros/reconfigure_record.h"
#include "cemrl_ros/wall_paced_diagnostics.h"

namespace cemrl_ros {

// Answers every Transition with the open-loop SineGait's Action (same stamp, episode
// and step): the controller of the demo until a trained policy exists, and train.launch's
// data collector. Without ~phases it takes SineGait::defaultPhases for the action size of
// the transitions it gets, so it answers any robot; ~phases of another size is an error
// it logs instead of answering. Live settings (dynamic_reconfigure, cfg/Gait.cfg, started
// from ~frequency and ~amplitude): frequency and amplitude, from the next transition.
class GaitNode {
 public:
  GaitNode(ros::NodeHandle nh, const ros::NodeHandle& pnh);
  // Answers transitions on the global queue until ROS shuts down (one thread: the
  // transitions, the reconfigurations and the diagnostics never run at once).
  void run() { ros::spin(); }

 private:
  void onTransition(const Transition::ConstPtr& msg);
  // Applied, or refused (SineGait's check) and `config` set back to the gait in force.
  void onReconfigure(GaitConfig& config, uint32_t level);
  Settings currentSettings() const;  // frequency (Hz), amplitude
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  bool phases_given_;
  std::unique_ptr<cemrl::SineGait> gait_;
  ros::Publisher action_pub_;
  ros::Subscriber transition_sub_;
  Eigen::VectorXd action_;
  uint64_t actions_ = 0;
  WallPacedDiagnostics diagnostics_;
  ros::WallTimer diagnostics_timer_;
  ReconfigureRecord reconfigured_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<GaitConfig>> reconfigure_;
};

}  // namespace cemrl_ros
