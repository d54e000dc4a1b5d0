#pragma once

#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

#include "cemrl/data/transition_features.h"
#include "cemrl/eigen_core.h"

namespace cemrl {

// One replay buffer for all tasks (task identity is unknown in non-stationary settings).
// A ring of transitions stored column-wise as float32. Each stored transition can be
// given back with its exact T-step context: the T transitions before it in the same
// episode, never crossing episodes, zero-padded (masked) at the episode start. Every
// transition links to its predecessor in the episode, so episodes from several robots
// may arrive interleaved; contexts are gathered by following the links on demand, and
// no window is stored twice.
class ReplayBuffer {
 public:
  ReplayBuffer(int capacity, int obs_dim, int action_dim, int latent_dim);

  // Appends one transition (never a reset marker). `episode` must identify the episode
  // uniquely across all sources feeding this buffer; `step` is the transition's step in
  // it (1, 2, ...). `task_param` is ground truth for evaluation and for the oracle z
  // ablation only, never for CEMRL's own training.
  // `base_task`: the index of the transition's base task (cheetah-mixed-tasks), read only
  // by class supervision (reconstruction.class_supervision); -1 unknown.
  // Throws std::invalid_argument on wrong sizes, non-finite values or a base task
  // outside [-1, 127].
  void add(uint64_t episode, int step, const Eigen::Ref<const Eigen::VectorXf>& state,
           const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
           const Eigen::Ref<const Eigen::VectorXf>& next_state, bool done,
           float task_param = 0.0f, int base_task = -1);

  int size() const { return size_; }
  int capacity() const { return capacity_; }
  int obsDim() const { return obs_dim_; }
  int actionDim() const { return action_dim_; }
  int latentDim() const { return latent_dim_; }
  // Encoder input per transition: [s, a, r, s'].
  int featureDim() const { return layout_.dim(); }
  uint64_t totalAdded() const { return total_added_; }

  // Slot i in 0..size()-1, oldest first.
  int slot(int i) const;
  // Uniform slots; with min_context > 0 only transitions with at least that many
  // context transitions available in the buffer.
  void sample(int count, std::mt19937_64& rng, std::vector<int>& slots, int min_context = 0) const;

  // Number of context transitions available for slot (<= T).
  int contextLength(int slot, int T) const;
  // Context features of each slot: features (featureDim x (T * B)), column b*T + k is
  // context entry k of target b (oldest first, the most recent at k = T - 1); mask
  // (T x B) is 1 for real entries, 0 for padding (whose features are zero).
  void gatherContexts(const std::vector<int>& slots, int T, Eigen::MatrixXf& features,
                      Eigen::MatrixXf& mask) const;
  // The slot of the transition just before `slot` in its episode, or -1 where there is
  // none (the episode's first step, a dropped step, an overwritten predecessor): the
  // links gatherContexts follows, for walking a window's slots without its features.
  int previousSlot(int slot) const { return previousLink(slot); }
  // Features of the slots themselves (featureDim x B).
  void gatherFeatures(const std::vector<int>& slots, Eigen::MatrixXf& features) const;

  // Per-slot storage, columns indexed by slot.
  const Eigen::MatrixXf& states() const { return states_; }
  const Eigen::MatrixXf& actions() const { return actions_; }
  const Eigen::RowVectorXf& rewards() const { return rewards_; }
  const Eigen::MatrixXf& nextStates() const { return next_states_; }
  bool done(int slot) const { return done_[slot] != 0; }
  uint64_t episode(int slot) const { return episode_[slot]; }
  int step(int slot) const { return step_[slot]; }
  float taskParam(int slot) const { return task_param_[slot]; }
  int baseTask(int slot) const { return base_task_[slot]; }

  // Task codes z, written by relabelling (latentDim x capacity).
  Eigen::MatrixXf& latents() { return latents_; }
  const Eigen::MatrixXf& latents() const { return latents_; }
  // The slot of the next transition of the same episode, or the slot itself when it is
  // the episode's last stored transition (SAC's next z).
  int nextSlot(int slot) const;

  // A byte image of the whole buffer (for resuming training) and its inverse; load
  // throws std::runtime_error when the image is truncated or has other dimensions.
  // Images written before base tasks were stored load with every base task -1.
  std::vector<uint8_t> serialize() const;
  void deserialize(const std::vector<uint8_t>& bytes);

 private:
  // Slot of the transition `back` places before `slot` in the same episode, or -1.
  int previousInEpisode(int slot, int back) const;
  // The link from `slot` to its predecessor, if that still holds the right transition.
  int previousLink(int slot) const;
  void rebuildEpisodeIndex();
  template <typename Col>
  void writeFeature(int slot, Col&& out) const;

  int capacity_, obs_dim_, action_dim_, latent_dim_;
  TransitionFeatures layout_;
  int size_ = 0;
  int head_ = 0;  // next slot to write
  uint64_t total_added_ = 0;
  Eigen::MatrixXf states_, actions_, next_states_, latents_;
  Eigen::RowVectorXf rewards_;
  std::vector<uint8_t> done_;
  std::vector<uint64_t> episode_;
  std::vector<int> step_;
  std::vector<float> task_param_;
  std::vector<int8_t> base_task_;
  std::vector<int> prev_, next_;  // links within the episode, -1 for none
  std::unordered_map<uint64_t, int> last_slot_;  // newest stored slot of each episode
};

}  // namespace cemrl
