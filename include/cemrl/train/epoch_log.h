#pragma once

#include <cstdint>

#include "cemrl/model/sac.h"
#include "cemrl/train/evaluator.h"
#include "cemrl/train/few_shot_evaluator.h"
#include "cemrl/train/reconstruction_trainer.h"

namespace cemrl {

// Where an epoch's wall clock went, in seconds. The parts leave out the small steps
// between them (refitting the normaliser, indexing contexts), so they sum to at most the
// epoch's seconds.
struct EpochSeconds {
  double collect = 0.0;         // collection episodes (cemrl_train), or what the caller
                                // of update() reports for the transitions it added
  double reconstruction = 0.0;  // ELBO steps of the encoder and decoder
  double relabel = 0.0;         // new z for every transition of the buffer
  double sac = 0.0;             // SAC updates
  double eval = 0.0;            // evaluation episodes
  double checkpoint = 0.0;      // checkpoint.ckpt, model.ckpt and kept models
};

// What one epoch did, one row of progress.csv (progress_csv.h).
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
  // SAC's settings after this epoch's updates (their schedules, sac_schedules.h).
  double target_entropy = 0.0;
  double q_lr = 0.0;
  double epoch_seconds = 0.0;
  EpochSeconds seconds;
};

}  // namespace cemrl
