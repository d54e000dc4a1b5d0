#pragma once

#include <memory>
#include <random>
#include <string>

#include "cemrl/data/normalizer.h"
#include "cemrl/io/checkpoint.h"
#include "cemrl/model/decoder.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/model/sac.h"
#include "cemrl/config/cemrl_config.h"

namespace cemrl {

// Everything a trained CEMRL agent is: the config it was built from, the encoder with
// its input normaliser, the decoder and the SAC agent, plus bookkeeping. Checkpoints
// hold it whole (the nodes read the parts they need) and, for resuming training, the
// optimiser states.
class CemrlModel {
 public:
  // Fresh networks, initialised from config.train.seed.
  explicit CemrlModel(const CemrlConfig& config);

  const CemrlConfig& config() const { return config_; }
  GmmEncoder<float>& encoder() { return *encoder_; }
  Decoder<float>& decoder() { return *decoder_; }
  Sac<float>& sac() { return *sac_; }
  const Sac<float>& sac() const { return *sac_; }
  Normalizer& normalizer() { return normalizer_; }
  const Normalizer& normalizer() const { return normalizer_; }

  uint32_t version = 0;     // increases with every checkpoint of a run
  uint64_t env_steps = 0;   // environment steps trained on
  double train_time = 0.0;  // s of training
  int epoch = 0;

  // Weights, normaliser, config and bookkeeping into `ckpt`; optimiser states of SAC
  // too when `with_optimizers` (the reconstruction optimiser belongs to its trainer).
  void write(Checkpoint& ckpt, bool with_optimizers) const;
  // A model from a checkpoint: networks rebuilt from the stored config, then every
  // tensor checked against them before anything is copied. Throws std::runtime_error
  // naming the file and the mismatch.
  static std::unique_ptr<CemrlModel> read(const Checkpoint& ckpt, bool with_optimizers);
  static std::unique_ptr<CemrlModel> load(const std::string& path);

 private:
  CemrlConfig config_;
  std::unique_ptr<GmmEncoder<float>> encoder_;
  std::unique_ptr<Decoder<float>> decoder_;
  std::unique_ptr<Sac<float>> sac_;
  Normalizer normalizer_;
};

// Adam state in and out of a checkpoint, under `prefix`.
void writeAdam(Checkpoint& ckpt, const std::string& prefix, const nn::Adam<float>& adam);
void readAdam(const Checkpoint& ckpt, const std::string& prefix, nn::Adam<float>& adam);

}  // namespace cemrl
