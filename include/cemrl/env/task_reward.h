#pragma once

#include "cemrl/env/task.h"

namespace cemrl {

// What the base tasks' rewards are computed from, measured over one frame-skipped step.
struct StepMeasures {
  double forward_velocity = 0.0;  // m/s: change of the torso's forward position / dt
  double pitch_velocity = 0.0;    // rad/s: change of the torso's angle about y (rooty) / dt
  double height = 0.0;            // m: torso height above its initial height, after the step
};

// The task's share of the reward (docs/training.md, Environments), control cost
// ctrl_cost_weight * sum_sq_action subtracted:
//   goal_velocity:  -|v_x - v_goal|
//   goal_direction: direction_weight * dir * v_x
//   rollover:       dir * pitch_velocity. +1 rewards a forward roll (MuJoCo's rooty turns
//                   about +y, which takes the head down), -1 a backward one.
//   stand_up:       height. As the released code: the rootz slide's position, the torso's
//                   height above where the model puts it (0.7 m for the half-cheetah), so
//                   lying flat earns about 0 and every metre higher one per step.
double taskReward(const Task& task, const StepMeasures& measures, double ctrl_cost_weight,
                  double sum_sq_action, double direction_weight);

}  // namespace cemrl
