#pragma once

namespace cemrl {

// The encoder's input for one context transition: [s, a, r, s'] and, with
// `previous_reward` (encoder.previous_reward), the reward of the transition before it in
// the same episode, 0 for the episode's first. One transition alone tells a goal-velocity
// reward -|v - g| only up to its sign (g = v +- |r|), and the per-transition Gaussian
// factors cannot carry two modes, so a window of a robot running steadily off its goal
// fuses to the robot's own speed or to the mirror goal 2v - g. Two consecutive rewards
// with the speeds between them tell the side: the robot's speed swings within a stride.
// The extra entry comes last, so every other offset is the same in both layouts.
struct TransitionFeatures {
  int obs_dim = 0;
  int action_dim = 0;
  bool previous_reward = false;

  int dim() const { return 2 * obs_dim + action_dim + 1 + (previous_reward ? 1 : 0); }
  int rewardRow() const { return obs_dim + action_dim; }
  int nextStateRow() const { return obs_dim + action_dim + 1; }

  // out: a column of dim() entries; `previous` is ignored without previous_reward.
  template <typename Out, typename S, typename A, typename S2>
  void write(Out&& out, const S& state, const A& action, float reward, const S2& next_state,
             float previous) const {
    out.segment(0, obs_dim) = state;
    out.segment(obs_dim, action_dim) = action;
    out[rewardRow()] = reward;
    out.segment(nextStateRow(), obs_dim) = next_state;
    if (previous_reward) out[nextStateRow() + obs_dim] = previous;
  }
};

}  // namespace cemrl
