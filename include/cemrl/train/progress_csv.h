#pragma once

#include <string>

#include "cemrl/train/epoch_log.h"

namespace cemrl {

// The columns of a run's progress.csv, one row per epoch (EpochLog). Plain runs have
// the base columns; pearl runs, scheduled runs and direction runs with classes add
// theirs; the seconds of each part of the epoch come last.
struct ProgressColumns {
  bool few_shot = false;        // pearl mode: eval_return_few_shot
  bool target_entropy = false;  // sac.target_entropy_final: target_entropy
  bool q_lr = false;            // sac.q_lr_final: q_lr
  // Direction tasks with several classes: whether the directions keep classes of their
  // own, per epoch, which merged classes do not show in the return.
  bool classes = false;

  std::string header() const;
  // Values not measured this epoch (evaluation every eval.every epochs) read nan.
  std::string row(const EpochLog& log) const;
};

}  // namespace cemrl
