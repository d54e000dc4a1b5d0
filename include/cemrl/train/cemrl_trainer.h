#pragma once

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <unordered_map>

#include "cemrl/data/replay_buffer.h"
#include "cemrl/env/environment.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/config/cemrl_config.h"
#include "cemrl/train/beside_collection.h"
#include "cemrl/train/collector.h"
#include "cemrl/train/epoch_log.h"
#include "cemrl/model/latent_ablation.h"
#include "cemrl/train/pearl_context.h"
#include "cemrl/train/progress_csv.h"
#include "cemrl/train/reconstruction_trainer.h"
#include "cemrl/train/relabeler.h"
#include "cemrl/train/run_directory.h"
#include "cemrl/train/sac_batch_builder.h"

namespace cemrl {

// The CEMRL epoch loop (paper Sec. 5.6, Algorithm 1): collect with the stochastic policy
// (Collector), refit the normaliser, train encoder and decoder, relabel the buffer, SAC
// updates, evaluate, checkpoint (RunDirectory). Everything random derives from
// config.train.seed (run_seeds.h), so a run is a function of its config (and, when
// resumed, of the checkpoint it resumed from).
//
// Pearl mode (train.context_mode: pearl) swaps in the PEARL baseline's context: the
// PearlCollector picks and remembers each episode's training task; the encoder trains
// and the buffer is relabelled on contexts from the task's other episodes
// (PearlContext); evaluation adds the few-shot protocol.
class CemrlTrainer {
 public:
  CemrlTrainer(const CemrlConfig& config, std::string out_dir);

  // Continues from out_dir's checkpoint. Throws std::runtime_error when it is missing or
  // corrupted, holds no replay buffer (with train.snapshot_buffer), belongs to another
  // config, or when progress.csv has other columns than this build writes.
  void resume();
  // Epochs until config.train.epochs; on_epoch after each one (progress display).
  void run(const std::function<void(const EpochLog&)>& on_epoch = nullptr);
  // One epoch: collect config.train.collect_episodes episodes, then update().
  EpochLog runEpoch();
  // The learning part of an epoch on whatever the buffer holds (refit the normaliser,
  // encoder/decoder, relabel, SAC), then evaluation and checkpoint by the schedule.
  // This is what the trainer node runs on transitions that arrive from outside.
  // collect_return/collect_seconds describe the collection before it, for the log.
  EpochLog update(double collect_return = 0.0, double collect_seconds = 0.0);
  // A transition from outside (a live topic, a bag). `episode` must be unique across
  // all sources; diverged transitions should not be added. Throws on bad sizes/values,
  // and std::logic_error in pearl mode (its context needs the task the trainer chose).
  // task_name (a Task message's name) gives the base task for class supervision.
  void addTransition(uint64_t episode, int step, const Eigen::VectorXf& state,
                     const Eigen::VectorXf& action, float reward, const Eigen::VectorXf& next_state,
                     bool done, float task_param, const std::string& task_name = "");
  void saveCheckpoint();
  std::string modelPath() const { return dir_.modelPath(); }
  // From this epoch on (0: never) every epoch's weights are kept as
  // models/model_<epoch>.ckpt beside model.ckpt, which only ever holds the last: the
  // deterministic policy's return moves a lot between epochs, so that a model can be
  // picked on episodes the report does not use (scripts/select_model.sh). Not part of
  // the config: a resumed run may keep models or not.
  void keepModelsFrom(int epoch) { keep_models_from_ = epoch; }

  CemrlModel& model() { return *model_; }
  ReplayBuffer& buffer() { return *buffer_; }
  int epoch() const { return model_->epoch; }
  const std::string& outDir() const { return dir_.path(); }

 private:
  bool pearl() const { return config_.train.context_mode == ContextMode::Pearl; }
  // update(), with train.collect_beside_updates the next epoch's batch collected beside
  // the learning when collect_ahead (runEpoch; never for transitions from outside).
  EpochLog updateEpoch(double collect_return, double collect_seconds, bool collect_ahead);
  int collectSteps() const;
  // The parts of update(), each timed into log.seconds.
  void learn(EpochLog& log);
  SacLosses trainSac(int steps);
  void evaluate(EpochLog& log);
  void saveFiles(int epoch);
  // The trainer's sections of checkpoint.ckpt beside the model's, and their inverse.
  void writeState(Checkpoint& full) const;
  void readState(const Checkpoint& full);

  CemrlConfig config_;
  RunDirectory dir_;
  ProgressColumns columns_;
  std::unique_ptr<CemrlModel> model_;
  std::unique_ptr<ReplayBuffer> buffer_;
  std::unique_ptr<Environment> env_;
  std::unique_ptr<ReconstructionTrainer> reconstruction_;
  Relabeler relabeler_;
  std::mt19937_64 rng_;
  // config.ablation on the policy's z (collection and SAC batches), its own stream.
  LatentAblation ablation_;
  int keep_models_from_ = 0;
  // Pearl mode: the training task of every collected episode, and the buffer grouped
  // by it (re-indexed before each use).
  std::unordered_map<uint64_t, int> episode_task_;
  PearlContext pearl_context_;
  std::unique_ptr<Collector> collector_;
  // train.collect_beside_updates: every collection episode comes from it (epoch 1's
  // before any update too), so that episodes are numbered in one sequence.
  std::unique_ptr<BesideCollection> beside_;
  SacBatchBuilder batch_builder_;
  SacBatch<float> batch_;
  std::vector<int> slots_;
};

}  // namespace cemrl
