#pragma once

#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "cemrl/env/env_config.h"
#include "cemrl/model/decoder.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/model/sac.h"
#include "cemrl/train/latent_ablation.h"
#include "cemrl/train/reconstruction_trainer.h"

namespace cemrl {

// The epoch loop (cemrl.md section 5).
struct TrainLoopConfig {
  int epochs = 100;
  uint64_t seed = 0;            // every random source of a run derives from it
  int buffer_capacity = 1000000;
  int collect_episodes = 20;    // per epoch, each on a random training task
  int collect_steps = 0;        // steps per collection episode; 0: the env's episode length
  int sac_steps = 2000;         // per epoch
  int sac_batch_size = 256;
  int checkpoint_every = 1;     // epochs
  bool snapshot_buffer = true;  // write the replay buffer with each checkpoint (resume)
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
};

struct CemrlConfig {
  EnvConfig env;
  EncoderConfig encoder;
  DecoderConfig decoder;
  ReconstructionConfig reconstruction;
  SacConfig sac;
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
};

}  // namespace cemrl
