#pragma once

namespace cemrl {

// The encoder's input for one context transition: [s, a, r, s'] (paper Sec. 5.4), the
// one layout the replay buffer's contexts, the acting window and the decoder's targets
// share.
struct TransitionFeatures {
  int obs_dim = 0;
  int action_dim = 0;

  int dim() const { return 2 * obs_dim + action_dim + 1; }
  int rewardRow() const { return obs_dim + action_dim; }
  int nextStateRow() const { return obs_dim + action_dim + 1; }

  // out: a column of dim() entries.
  template <typename Out, typename S, typename A, typename S2>
  void write(Out&& out, const S& state, const A& action, float reward, const S2& next_state) const {
    out.segment(0, obs_dim) = state;
    out.segment(obs_dim, action_dim) = action;
    out[rewardRow()] = reward;
    out.segment(nextStateRow(), obs_dim) = next_state;
  }
};

}  // namespace cemrl
