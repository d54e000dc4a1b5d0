#include "cemrl/env/environment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cemrl {

Environment::Environment(const EnvConfig& config)
    : config_((config.validate(), config)),
      sim_(config.resolvedModelFile()),
      robot_(makeRobot(config.robot, sim_.mujocoModel())),
      task_set_(config.tasks),
      trigger_(config.trigger),
      dt_(config.frame_skip * sim_.timestep()) {
  const mjModel* m = sim_.model();
  // The checks that robot, model and config fit together live in EnvSpec, which the
  // config check runs without building an environment.
  spec_ = EnvSpec::of(config, sim_.mujocoModel(), *robot_);
  robot_observation_.resize(robot_->observationDim());
  if (!config.observe_forward_position) dropped_ = robot_->forwardPositionIndex();
  observation_.resize(robot_->observationDim() - (dropped_ >= 0 ? 1 : 0));
  ctrl_low_.resize(m->nu);
  ctrl_high_.resize(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    const bool limited = m->actuator_ctrllimited[i];
    ctrl_low_[i] = limited ? m->actuator_ctrlrange[2 * i] : -1.0;
    ctrl_high_[i] = limited ? m->actuator_ctrlrange[2 * i + 1] : 1.0;
  }
  if (!config.healthy_z_range.empty()) {
    robot_->setHealthyZRange(config.healthy_z_range[0], config.healthy_z_range[1]);
  }
  if (config.tasks.includes(TaskFamily::Rollover) || config.tasks.includes(TaskFamily::StandUp)) {
    rooty_qpos_ = sim_.qposAddress("rooty");
    rootz_qpos_ = sim_.qposAddress("rootz");
  }
  transition_.state = Eigen::VectorXd::Zero(observationDim());
  transition_.next_state = Eigen::VectorXd::Zero(observationDim());
  transition_.action = Eigen::VectorXd::Zero(actionDim());
  task_ = task_set_.tasks(TaskSplit::Train).front();
}

std::vector<JointState> Environment::jointStates() const {
  const mjModel* m = sim_.model();
  const mjData* d = sim_.data();
  const std::vector<std::string>& joints = robot_->actuatedJoints();
  std::vector<JointState> states(joints.size());
  for (size_t i = 0; i < joints.size(); ++i) {
    const int id = sim_.jointId(joints[i]);
    states[i].name = joints[i];
    states[i].position = d->qpos[m->jnt_qposadr[id]];
    states[i].velocity = d->qvel[m->jnt_dofadr[id]];
    // Actuator i drives joint i (checked when the robot was built).
    states[i].effort = d->ctrl[i] * m->actuator_gear[6 * i];
  }
  return states;
}

BodyPose Environment::basePose() const {
  const mjData* d = sim_.data();
  const int body = sim_.bodyId(robot_->baseBody());
  BodyPose pose;
  for (int k = 0; k < 3; ++k) pose.position[k] = d->xpos[3 * body + k];
  for (int k = 0; k < 4; ++k) pose.orientation[k] = d->xquat[4 * body + k];
  return pose;
}

BodyVelocity Environment::baseVelocity() const {
  const int body = sim_.bodyId(robot_->baseBody());
  // mjOBJ_XBODY: the body frame of xpos / xquat (mjOBJ_BODY would be its inertial frame,
  // at the centre of mass along the principal axes); flg_local 1: both parts in that
  // frame, about its origin; MuJoCo orders them
  // angular then linear.
  mjtNum twist[6];
  mj_objectVelocity(sim_.model(), sim_.data(), mjOBJ_XBODY, body, twist, 1);
  BodyVelocity v;
  for (int k = 0; k < 3; ++k) {
    v.angular[k] = twist[k];
    v.linear[k] = twist[3 + k];
  }
  return v;
}

void Environment::setTrigger(const TriggerConfig& trigger) {
  trigger_.setConfig(trigger, robot_->forwardPosition(sim_), rng_);
  config_.trigger = trigger;
}

void Environment::checkTaskFits(const Task& task) const {
  validateTask(task);
  if (!config_.tasks.includes(task.family)) {
    std::string families;
    for (TaskFamily f : config_.tasks.baseTasks()) {
      families += (families.empty() ? "" : ", ") + toString(f);
    }
    throw std::invalid_argument("task " + task.describe() + " does not fit this environment (" +
                                families + ")");
  }
}

Task Environment::withCanonicalIndex(Task task) const {
  if (task.family == TaskFamily::GoalVelocity) return task;
  // Fixed tasks sit at the same index in both splits (TaskSet): a commanded direction
  // is flipped by the location trigger like any other.
  for (const Task& t : task_set_.tasks(TaskSplit::Train)) {
    if (t.family == task.family && t.params == task.params) task.index = t.index;
  }
  return task;
}

const Transition& Environment::reset(uint64_t seed, const std::optional<Task>& task) {
  if (task) checkTaskFits(*task);
  rng_.seed(seed);
  if (task) {
    task_ = withCanonicalIndex(*task);
  } else if (pending_task_) {
    // A command that arrived after the last step of an episode applies to the next one.
    task_ = *pending_task_;
  } else if (const Task* start = task_set_.startTask(split_)) {
    task_ = *start;
  } else {
    task_ = task_set_.draw(split_, rng_);
  }
  pending_task_.reset();
  trigger_.reset(rng_);

  const mjModel* m = sim_.model();
  mjData* d = sim_.data();
  sim_.resetData();
  std::uniform_real_distribution<double> pos_noise(-config_.reset_noise_qpos,
                                                   config_.reset_noise_qpos);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + pos_noise(rng_);
  if (config_.reset_noise_qvel_distribution == NoiseDistribution::Uniform) {
    std::uniform_real_distribution<double> vel_noise(-config_.reset_noise_qvel,
                                                     config_.reset_noise_qvel);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = vel_noise(rng_);
  } else {
    std::normal_distribution<double> vel_noise(0.0, 1.0);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = config_.reset_noise_qvel * vel_noise(rng_);
  }
  // The noise leaves free-joint quaternions (ant) off unit length; MuJoCo would
  // normalise them in the first step anyway. No-op for models without free or ball
  // joints (half_cheetah, walker2d, hopper).
  mj_normalizeQuat(m, d->qpos);
  sim_.forward();
  observe();

  // One tick of sim time for the reset itself keeps every stamp unique and increasing.
  clock_ += dt_;
  ++episodes_started_;
  episode_over_ = false;
  clipped_ = 0;

  Transition& t = transition_;
  t.episode = episodes_started_;
  t.step = 0;
  t.time = clock_;
  t.reset = true;
  t.state = observation_;
  t.action.setZero();
  t.reward = 0.0;
  t.next_state = observation_;
  t.done = t.truncated = t.diverged = false;
  t.task = task_;
  t.forward_velocity = 0.0;
  t.forward_position = robot_->forwardPosition(sim_);
  return t;
}

const Transition& Environment::step(const Eigen::Ref<const Eigen::VectorXd>& action) {
  if (episode_over_) throw std::logic_error("episode is over: call reset() first");
  if (action.size() != actionDim()) {
    throw std::invalid_argument("action has " + std::to_string(action.size()) +
                                " entries, expected " + std::to_string(actionDim()));
  }
  if (!action.allFinite()) throw std::invalid_argument("action has NaN or inf entries");

  if (pending_task_) {
    task_ = *pending_task_;
    pending_task_.reset();
  }

  Transition& t = transition_;
  t.reset = false;
  t.state = observation_;
  clipped_ = 0;
  mjData* d = sim_.data();
  for (int i = 0; i < actionDim(); ++i) {
    const double a = std::clamp(action[i], -1.0, 1.0);
    if (a != action[i]) ++clipped_;
    t.action[i] = a;
    // [-1, 1] onto the actuator's control range.
    d->ctrl[i] = ctrl_low_[i] + 0.5 * (a + 1.0) * (ctrl_high_[i] - ctrl_low_[i]);
  }

  const double x_before = robot_->forwardPosition(sim_);
  const double pitch_before = rooty_qpos_ >= 0 ? d->qpos[rooty_qpos_] : 0.0;
  const bool ok = sim_.step(config_.frame_skip);
  clock_ += dt_;
  t.time = clock_;
  t.step += 1;
  t.task = task_;

  if (!ok) {
    // MuJoCo has already reset its state or it holds NaN: end the episode, flagged,
    // and hand on the last finite state instead of garbage.
    t.next_state = observation_;
    t.reward = 0.0;
    t.done = false;
    t.truncated = true;
    t.diverged = true;
    t.forward_velocity = 0.0;
    episode_over_ = true;
    return t;
  }

  observe();
  const double x_after = robot_->forwardPosition(sim_);
  t.next_state = observation_;
  t.forward_position = x_after;
  t.forward_velocity = (x_after - x_before) / dt_;
  StepMeasures measures;
  measures.forward_velocity = t.forward_velocity;
  if (rooty_qpos_ >= 0) {
    measures.pitch_velocity = (d->qpos[rooty_qpos_] - pitch_before) / dt_;
    measures.height = d->qpos[rootz_qpos_];
  }
  const bool healthy = robot_->healthy(sim_);
  t.reward = reward(measures, t.action.squaredNorm(), healthy);
  // An unhealthy state is a real terminal of the MDP (done), unlike the time limit.
  // Both can hold on the same step.
  t.done = !healthy && config_.terminate_when_unhealthy;
  t.diverged = false;
  t.truncated = t.step >= config_.episode_length;
  episode_over_ = t.done || t.truncated;

  if (!episode_over_ && trigger_.update(x_after, rng_)) {
    task_ = task_set_.draw(split_, rng_, task_.index);
  }
  return t;
}

void Environment::setTask(const Task& task) {
  checkTaskFits(task);
  pending_task_ = withCanonicalIndex(task);
}

void Environment::observe() {
  robot_->observe(sim_, robot_observation_);
  if (dropped_ < 0) {
    observation_ = robot_observation_;
    return;
  }
  const Eigen::Index n = robot_observation_.size();
  observation_.head(dropped_) = robot_observation_.head(dropped_);
  observation_.tail(n - dropped_ - 1) = robot_observation_.tail(n - dropped_ - 1);
}

double Environment::reward(const StepMeasures& measures, double sum_sq_action, bool healthy) {
  double r = taskReward(task_, measures, config_.ctrl_cost_weight, sum_sq_action,
                        config_.direction_reward_weight);
  // Terms with a zero weight are skipped, not added as 0, so that the half-cheetah's
  // rewards stay bit for bit what they were (and no contact forces are computed).
  if (config_.alive_bonus != 0.0 && (healthy || config_.terminate_when_unhealthy)) {
    r += config_.alive_bonus;
  }
  if (config_.contact_cost_weight != 0.0) {
    r -= config_.contact_cost_weight * clippedContactForceSquares(sim_);
  }
  return r;
}

}  // namespace cemrl
