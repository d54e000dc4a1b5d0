#pragma once

#include <string>

#include "cemrl/eigen_core.h"

#include "cemrl/model/task_inference.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"

namespace cemrl_ros {

// Fills the belief part of `out`; header, episode, step and model_version are the
// caller's. Reuses out's arrays, so a message kept across ticks does not reallocate.
void toMsg(const cemrl::Belief& belief, TaskBelief& out);

// z of a belief message that fits a model with `num_classes` classes and `latent_dim`
// latent dimensions: every array of the right size, the class index in range and z
// finite. Otherwise false with a reason (out untouched).
bool beliefFromMsg(const TaskBelief& msg, int num_classes, int latent_dim, Eigen::VectorXf& z,
                   std::string& reason);

// A transition as the networks read it (float).
struct TransitionInput {
  Eigen::VectorXf state, action, next_state;
  float reward = 0.0f;
};

// Copies a transition that fits `obs_dim` / `action_dim` into `out`; otherwise false
// with a reason. Values must be finite after the conversion to float, since that is
// what the encoder sees (1e39 is a finite double but an infinite float).
// Shared by the inference, policy and trainer nodes.
bool transitionFromMsg(const Transition& msg, int obs_dim, int action_dim, TransitionInput& out,
                       std::string& reason);

}  // namespace cemrl_ros
