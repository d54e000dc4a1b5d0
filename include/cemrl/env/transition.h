#pragma once

#include <cstdint>

#include "cemrl/eigen_core.h"

#include "cemrl/env/task.h"

namespace cemrl {

// One control step (s, a, r, s') with its bookkeeping. The first transition of an
// episode is a reset marker: only next_state (the initial state) is meaningful, so that
// a graph that answers transitions with actions has something to answer first.
struct Transition {
  uint64_t episode = 0;
  int step = 0;          // steps taken in this episode (0 on the reset marker)
  double time = 0.0;     // simulated time after the step, s, monotonic across episodes
  bool reset = false;
  Eigen::VectorXd state;
  Eigen::VectorXd action;  // as applied: clipped to [-1, 1]
  double reward = 0.0;
  Eigen::VectorXd next_state;
  bool done = false;       // terminal state of the MDP (never for the cheetah)
  bool truncated = false;  // episode ended by the time limit or by divergence
  bool diverged = false;   // physics blew up; next_state repeats the last finite state
  Task task;               // ground truth for evaluation and plots only
  double forward_velocity = 0.0;  // m/s over the step
  double forward_position = 0.0;  // m after the step
};

}  // namespace cemrl
