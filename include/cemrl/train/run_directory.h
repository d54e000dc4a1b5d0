#pragma once

#include <string>

#include "cemrl/io/checkpoint.h"
#include "cemrl/model/cemrl_model.h"

namespace cemrl {

// The files of a training run:
//   checkpoint.ckpt  everything resume needs: the model with its optimisers and the
//                    trainer's state (the replay buffer too with train.snapshot_buffer),
//                    in one file, so that one rename commits it all;
//   model.ckpt       the weights only, what the nodes and cemrl_eval load;
//   models/model_<epoch>.ckpt  each epoch's weights, for the epochs the caller keeps;
//   progress.csv     one row per epoch (ProgressColumns);
//   config.yaml      the config of the run.
class RunDirectory {
 public:
  // Creates the directory. A run killed while saving leaves "<file>.tmp.<pid>" behind:
  // those of dead writers are removed (a live writer's are kept).
  explicit RunDirectory(std::string path);

  const std::string& path() const { return path_; }
  std::string modelPath() const;
  std::string checkpointPath() const;

  void writeConfig(const std::string& yaml) const;
  // model.ckpt from `model`, then checkpoint.ckpt from `full`.
  void saveCheckpoint(const CemrlModel& model, const Checkpoint& full) const;
  void keepModel(const CemrlModel& model, int epoch) const;
  // checkpoint.ckpt; throws std::runtime_error when it is missing or corrupted, or was
  // written with a config other than `config_yaml`.
  Checkpoint loadCheckpoint(const std::string& config_yaml) const;

  // Appends one row, after the header when the file is new (or empty).
  void appendProgress(const std::string& header, const std::string& row) const;
  // Throws std::runtime_error when progress.csv exists with another header (a run of a
  // build that wrote other columns): its rows would not line up with this build's.
  void requireProgressHeader(const std::string& header) const;

 private:
  std::string path_;
};

}  // namespace cemrl
