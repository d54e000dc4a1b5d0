#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "cemrl/env/body_pose.h"
#include "cemrl/env/body_velocity.h"
#include "cemrl/env/env_config.h"
#include "cemrl/env/env_spec.h"
#include "cemrl/env/joint_state.h"
#include "cemrl/env/mujoco_sim.h"
#include "cemrl/env/robot.h"
#include "cemrl/env/task_reward.h"
#include "cemrl/env/task_set.h"
#include "cemrl/env/task_trigger.h"
#include "cemrl/env/transition.h"

namespace cemrl {

// A non-stationary MuJoCo task environment: the robot, the task sets, the trigger that
// changes the task inside an episode, and the reward of docs/training.md (Environments):
//   velocity:  -|v_x - v_goal|            - ctrl_cost_weight * sum a^2
//   direction: direction_reward_weight * dir * v_x - ctrl_cost_weight * sum a^2
//   rollover, stand-up (cheetah-mixed-tasks): see task_reward.h
// plus alive_bonus and minus contact_cost_weight * clippedContactForceSquares, each
// only when its weight is non-zero. An episode ends by the time limit (truncated), by
// divergence (truncated, diverged) or, for robots with a healthy-state check
// (walker2d, hopper, ant), by an unhealthy state after a step (done: a real terminal;
// with terminate_when_unhealthy false the episode goes on and only the alive bonus stops).
class Environment {
 public:
  explicit Environment(const EnvConfig& config);

  const EnvConfig& config() const { return config_; }
  // Dimensions, joint names and limits: what EnvSpec::fromConfig gives without building
  // an environment.
  const EnvSpec& spec() const { return spec_; }
  // The robot's observation, less the forward position when the config says so.
  int observationDim() const { return static_cast<int>(observation_.size()); }
  int actionDim() const { return sim_.model()->nu; }
  double dt() const { return dt_; }
  const TaskSet& taskSet() const { return task_set_; }
  const Robot& robot() const { return *robot_; }
  // Whether an episode can end in a terminal state (Transition::done), not only by the
  // time limit: a robot with a healthy-state check and env.terminate_when_unhealthy.
  bool canTerminate() const {
    return robot_->hasHealthCheck() && config_.terminate_when_unhealthy;
  }

  // Tasks for resets and trigger re-draws come from this split (default Train).
  void setTaskSplit(TaskSplit split) { split_ = split; }

  // Starts an episode. Reset noise, trigger landmarks/intervals and task re-draws of the
  // episode all come from `seed`. Without a task, a commanded one not yet applied is
  // used, else one is drawn from the current split.
  // Returns the reset-marker transition (initial state in next_state).
  const Transition& reset(uint64_t seed, const std::optional<Task>& task = std::nullopt);

  // One control step. The action must have actionDim() finite entries (else
  // std::invalid_argument); entries outside [-1, 1] are clipped (counted in
  // lastClippedCount()). Throws std::logic_error after the episode ended.
  const Transition& step(const Eigen::Ref<const Eigen::VectorXd>& action);

  // A task given by command: it applies from the next step on. Throws
  // std::invalid_argument for a task that does not fit this environment.
  void setTask(const Task& task);

  // Throws std::invalid_argument for a task that does not fit this environment (a
  // family that is not one of its base tasks, bad parameters).
  void checkTaskFits(const Task& task) const;

  const Task& currentTask() const { return task_; }
  bool episodeOver() const { return episode_over_; }
  int lastClippedCount() const { return clipped_; }
  const TaskTrigger& trigger() const { return trigger_; }
  // Changes the trigger of this and later episodes (TaskTrigger::setConfig: the next
  // change is drawn from the robot's position and step now; config().trigger follows).
  // Throws std::invalid_argument for an invalid config and keeps the old one.
  void setTrigger(const TriggerConfig& trigger);
  const Transition& lastTransition() const { return transition_; }
  // Simulated time of the last transition; never goes backwards, resets included.
  double time() const { return clock_; }

  // The actuated joints' states now, in actuator order (robot().actuatedJoints()): what
  // a driver of the real robot would publish as joint_states.
  std::vector<JointState> jointStates() const;
  // The world pose of the robot's base body (robot().baseBody()): the tf world -> base.
  BodyPose basePose() const;
  // The base body's velocity in its own frame (the twist of nav_msgs/Odometry, whose
  // child frame is the base). From the same MuJoCo kinematics as basePose(), those of
  // the state before the last physics substep, so that pose and twist agree.
  BodyVelocity baseVelocity() const;
  // Direct access for tests that inject faults.
  MujocoSim& sim() { return sim_; }
  const MujocoSim& sim() const { return sim_; }

 private:
  // The task's reward plus the robot's terms; computes contact forces when weighted.
  double reward(const StepMeasures& measures, double sum_sq_action, bool healthy);
  // A commanded task with the index of its task-set twin, so that triggers treat it like
  // any other task of the set (goal velocities keep -1).
  Task withCanonicalIndex(Task task) const;

  EnvConfig config_;
  MujocoSim sim_;
  std::unique_ptr<Robot> robot_;
  EnvSpec spec_;
  TaskSet task_set_;
  TaskTrigger trigger_;
  TaskSplit split_ = TaskSplit::Train;
  std::mt19937_64 rng_;
  double dt_ = 0.0;
  double clock_ = 0.0;
  uint64_t episodes_started_ = 0;
  bool episode_over_ = true;
  int clipped_ = 0;
  Task task_;
  std::optional<Task> pending_task_;
  // robot_->observe() into robot_observation_, then observation_ without `dropped_`.
  void observe();
  Eigen::VectorXd robot_observation_;
  int dropped_ = -1;
  Eigen::VectorXd observation_;
  Eigen::VectorXd ctrl_low_, ctrl_high_;
  // qpos of the planar root's hinge and height slide, for rollover and stand-up; -1 when
  // no base task needs them.
  int rooty_qpos_ = -1;
  int rootz_qpos_ = -1;
  Transition transition_;
};

}  // namespace cemrl
