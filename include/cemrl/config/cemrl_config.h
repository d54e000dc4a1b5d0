#pragma once

#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "cemrl/config/decoder_config.h"
#include "cemrl/config/encoder_config.h"
#include "cemrl/config/latent_ablation_config.h"
#include "cemrl/config/reconstruction_config.h"
#include "cemrl/config/sac_config.h"
#include "cemrl/config/step_schedule.h"
#include "cemrl/nn/gemm_bf16.h"
#include "cemrl/env/env_config.h"

namespace cemrl {

// Where the encoder's context comes from.
//   Cemrl: the last T transitions of the running episode (zero-shot, paper Sec. 5.2).
//   Pearl: the PEARL baseline (paper sec. 2.3): a set of T transitions drawn from the
//          same task's earlier/other episodes, one posterior per episode, few-shot
//          evaluation. Needs K = 1, a stationary environment and no z ablation.
enum class ContextMode { Cemrl, Pearl };

std::string toString(ContextMode mode);
// Throws std::invalid_argument naming the known modes.
ContextMode contextModeFromString(const std::string& name);

// The epoch loop (paper Sec. 5.6, Algorithm 1).
struct TrainLoopConfig {
  int epochs = 100;
  uint64_t seed = 0;            // every random source of a run derives from it
  // Threads of the SAC and ELBO updates, 1 or 2: the same result, 2 faster on two cores.
  int threads = 1;
  int buffer_capacity = 1000000;
  int collect_episodes = 20;    // per epoch, each on a random training task
  int collect_steps = 0;        // steps per collection episode; 0: the env's episode length
  int sac_steps = 2000;         // per epoch
  int sac_batch_size = 256;
  int checkpoint_every = 1;     // epochs
  bool snapshot_buffer = true;  // write the replay buffer with each checkpoint (resume)
  ContextMode context_mode = ContextMode::Cemrl;
  // Pearl mode: collection episodes run in groups of this many on one training task, so
  // that every task collected has other episodes to draw its context from.
  int pearl_episodes_per_task = 2;
  // z of the next state in SAC's target (train.next_z): true ("same", the default) the
  // transition's own z, so that one target never mixes two windows' codes (wrong only on
  // the one step where the task changed); false ("next") the stored z of the next
  // transition, what the policy acts on there.
  bool same_next_z = true;
  // Arithmetic of the ELBO steps' and SAC updates' matrix products (train.precision):
  // fp32, or bf16 operands with fp32 accumulation (nn/gemm_bf16.h; the AVX512-BF16
  // kernel where the CPU has it, the same bits emulated elsewhere). Collection,
  // relabelling, evaluation and the nodes stay fp32 whatever this says.
  nn::Precision precision = nn::Precision::Fp32;
  // train.collect_beside_updates: collect the next epoch's episodes on a thread of their
  // own, with a copy of the policy and encoder taken before this epoch's updates, while
  // the updates run (one epoch of policy lag; beside_collection.h).
  bool collect_beside_updates = false;
};

// Evaluation: deterministic policy, zero context at start, online z every tick.
struct EvalConfig {
  int episodes = 5;             // on test tasks, with switches and again without
  int episode_length = 0;       // 0: the env's
  TriggerConfig switching{TriggerMode::Time, 100, 200, 10.0, 5.0};
  int every = 1;                // epochs
  double tolerance = 0.3;       // m/s: "settled" after a change
  int settle_window = 5;        // ticks of moving average for the settled test
  int exclude_after_change = 40;  // ticks after a change left out of the tracking error
  // Pearl mode: episodes per test task in the few-shot protocol; the last is reported.
  // PEARL's cheetah-vel setting: 600 eval steps of 200-step paths = 3 trajectories.
  int few_shot_episodes = 3;
};

struct CemrlConfig {
  EnvConfig env;
  EncoderConfig encoder;
  DecoderConfig decoder;
  ReconstructionConfig reconstruction;
  SacConfig sac;
  StepSchedule entropy_schedule;  // sac.target_entropy_final, _anneal_steps
  StepSchedule q_lr_schedule;     // sac.q_lr_final, _anneal_steps: both critics
  TrainLoopConfig train;
  EvalConfig eval;
  // The policy's view of z in collection, SAC updates and evaluation (paper 7.2).
  LatentAblationConfig ablation;
  std::string yaml;  // the document it was read from, stored in checkpoints

  // Reads every section of a config document; dimensions that follow from the robot
  // (observation, action, encoder input) are filled in from the environment's model.
  // Unknown keys and bad values throw std::invalid_argument naming them.
  static CemrlConfig fromYaml(const YAML::Node& root);
  static CemrlConfig fromFile(const std::string& path);
  static CemrlConfig fromText(const std::string& yaml);

  // train.threads and the copies the SAC, encoder and decoder configs take of it.
  void setThreads(int threads) {
    train.threads = sac.threads = encoder.threads = decoder.threads = threads;
  }
};

}  // namespace cemrl
