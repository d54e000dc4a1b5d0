#pragma once

#include <cstdint>
#include <exception>
#include <memory>
#include <random>
#include <thread>

#include "cemrl/data/replay_buffer.h"
#include "cemrl/env/environment.h"
#include "cemrl/io/checkpoint.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/train/cemrl_collector.h"
#include "cemrl/config/cemrl_config.h"
#include "cemrl/model/latent_ablation.h"

namespace cemrl {

// train.collect_beside_updates (issue 46 item 4): the episodes of epoch e + 1 are
// collected on a thread of their own while epoch e's updates run on the others, with a
// copy of the model taken before those updates: the episodes act with the weights of
// epoch e - 1 (one epoch of policy lag), the price of hiding collection's wall clock
// behind the updates'.
//
// Why results never depend on thread timing: the thread shares nothing the updates
// write. It acts on its own copy of the model (policy, encoder, normaliser), steps its
// own Environment (every reset is seeded by the episode's number, run_seeds.h), draws
// from its own stream, reseeded for each batch from the run seed and the epoch, and
// stores into its own staging buffer, which the trainer moves into the replay buffer
// only after join, at the start of the epoch that trains on it.
// Only CEMRL's context and no z ablation (the config refuses the others): the ablation's
// noise stream and pearl's episode-task index are shared with the updates.
class BesideCollection {
 public:
  explicit BesideCollection(const CemrlConfig& config);
  ~BesideCollection();  // waits for a batch still running (its error is dropped)
  BesideCollection(const BesideCollection&) = delete;
  BesideCollection& operator=(const BesideCollection&) = delete;

  // Starts collecting `episodes` episodes of at most `steps` steps with a copy of `model`
  // as it is now, on a new thread, into the staging buffer. `epoch` (the epoch whose
  // updates run beside; 0 for the first batch, collected before any update) seeds the
  // batch's action samples. Throws std::logic_error while a batch runs or is staged.
  void start(const CemrlModel& model, int episodes, int steps, int epoch);
  // Waits for the running batch (none: returns at once); rethrows its error. Returns the
  // seconds this call waited, the collection time the updates did not hide.
  double finish();

  bool staged() const { return staged_ != nullptr && !thread_.joinable(); }
  const ReplayBuffer* stagedBuffer() const { return staged() ? staged_.get() : nullptr; }
  double stagedReturn() const { return return_; }  // mean return of the staged batch
  // Appends the staged transitions to `buffer` in the order they were collected and
  // empties the stage. Returns how many (the env steps they count for).
  int moveInto(ReplayBuffer& buffer);

  // One epoch's collection at most: train.collect_episodes x its steps per episode.
  int capacity() const;

  // Episodes started so far (numbered from 1, as the plain collector numbers them).
  uint64_t episodesCollected() const { return collector_.episodesCollected(); }
  void setEpisodesCollected(uint64_t episodes) { collector_.setEpisodesCollected(episodes); }

  // The staged batch into a checkpoint (a run resumed from it trains on the same
  // episodes), and back. read() replaces whatever is staged; without the sections
  // nothing is staged.
  void write(Checkpoint& ckpt) const;
  void read(const Checkpoint& ckpt, const std::string& path);

 private:
  const CemrlConfig& config_;
  Environment env_;
  std::mt19937_64 rng_;
  LatentAblation ablation_;  // inactive (refused with ablations): apply() is a no-op
  CemrlCollector collector_;
  std::unique_ptr<CemrlModel> snapshot_;
  std::unique_ptr<ReplayBuffer> staged_;
  double return_ = 0.0;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace cemrl
