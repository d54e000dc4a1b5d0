#pragma once

#include <functional>
#include <memory>
#include <random>
#include <string>

#include "cemrl/data/replay_buffer.h"
#include "cemrl/env/environment.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/train/cemrl_config.h"
#include "cemrl/train/evaluator.h"
#include "cemrl/train/few_shot_evaluator.h"
#include "cemrl/train/latent_ablation.h"
#include "cemrl/train/pearl_context.h"
#include "cemrl/train/reconstruction_trainer.h"
#include "cemrl/train/relabeler.h"
#include "cemrl/train/sac_batch_builder.h"

namespace cemrl {

// What one epoch did, one row of progress.csv.
struct EpochLog {
  int epoch = 0;
  uint64_t env_steps = 0;
  double wall_time = 0.0;        // s since the run started (resumed runs continue it)
  double collect_return = 0.0;   // mean return of this epoch's collection episodes
  EvalStats eval_switch, eval_fixed;  // with and without task changes inside episodes
  bool evaluated = false;
  FewShotStats eval_few_shot;  // pearl mode only
  ReconstructionStats reconstruction;
  SacLosses sac;
  double epoch_seconds = 0.0;
};

// The CEMRL epoch loop (paper Sec. 5.6, Algorithm 1): collect with the stochastic policy and
// online z, refit the normaliser, train encoder and decoder, relabel the buffer, SAC
// updates, evaluate. Everything random derives from config.train.seed, so a run is a
// function of its config (and, when resumed, of the checkpoint it resumed from).
//
// Pearl mode (train.context_mode: pearl) swaps in the PEARL baseline's context: each
// collection episode runs on a training task the trainer picks (pearl_episodes_per_task
// in a row) and remembers, acts on one z sampled from the posterior of a context drawn
// from that task's earlier episodes (PEARL's posterior sampling; the prior when there
// are none); the encoder trains and the buffer is relabelled on contexts from the
// task's other episodes (PearlContext); evaluation adds the few-shot protocol.
//
// Output directory: checkpoint.ckpt (everything needed to resume, the replay buffer too
// when train.snapshot_buffer), model.ckpt (weights only, what the nodes and cemrl_eval
// load), progress.csv (one row per epoch), config.yaml, and with keepModelsFrom
// models/model_<epoch>.ckpt (the weights of each epoch from then on). Runs of older
// versions kept the buffer in a separate buffer.snapshot; resume still reads it.
class CemrlTrainer {
 public:
  CemrlTrainer(const CemrlConfig& config, std::string out_dir);

  // Continues from out_dir's checkpoint (and, for an older run, its buffer.snapshot).
  // Throws std::runtime_error when they are missing, corrupted, out of step with each
  // other, or belong to another config.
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
  std::string modelPath() const;
  // From this epoch on (0: never) every epoch's weights are kept as
  // models/model_<epoch>.ckpt beside model.ckpt, which only ever holds the last: the
  // deterministic policy's return moves a lot between epochs, so that a model can be
  // picked on episodes the report does not use (scripts/select_model.sh). Not part of
  // the config: a resumed run may keep models or not.
  void keepModelsFrom(int epoch) { keep_models_from_ = epoch; }

  CemrlModel& model() { return *model_; }
  ReplayBuffer& buffer() { return *buffer_; }
  int epoch() const { return model_->epoch; }
  const std::string& outDir() const { return out_dir_; }

 private:
  double collect(int episodes, int steps);
  double collectPearl(int episodes, int steps);
  bool pearl() const { return config_.train.context_mode == ContextMode::Pearl; }
  // Direction tasks with several classes: the evaluation's class statistics are logged.
  bool directionClasses() const {
    return !config_.env.tasks.mixed() && config_.env.tasks.family == TaskFamily::GoalDirection &&
           config_.encoder.num_classes > 1;
  }
  SacLosses trainSac(int steps);
  void appendCsv(const EpochLog& log);
  void saveModel(const std::string& path) const;

  CemrlConfig config_;
  std::string out_dir_;
  std::unique_ptr<CemrlModel> model_;
  std::unique_ptr<ReplayBuffer> buffer_;
  std::unique_ptr<Environment> env_;
  std::unique_ptr<ReconstructionTrainer> reconstruction_;
  Relabeler relabeler_;
  std::mt19937_64 rng_;
  // config.ablation on the policy's z (collection and SAC batches), its own stream.
  LatentAblation ablation_;
  uint64_t episodes_collected_ = 0;
  double wall_offset_ = 0.0;  // wall time of the run before this process
  int keep_models_from_ = 0;
  // Pearl mode: the training task of every collected episode, and the buffer grouped
  // by it (re-indexed before each use).
  std::unordered_map<uint64_t, int> episode_task_;
  PearlContext pearl_context_;
  SacBatchBuilder batch_builder_;
  SacBatch<float> batch_;
  std::vector<int> slots_;
};

}  // namespace cemrl
