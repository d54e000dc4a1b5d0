#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "cemrl/config/latent_ablation_config.h"
#include "cemrl/eigen_core.h"

namespace cemrl {

// Applies one LatentAblationConfig to task codes, with its own random stream so that
// switching the ablation off leaves every other random draw of a run as it was.
class LatentAblation {
 public:
  explicit LatentAblation(const LatentAblationConfig& config);

  const LatentAblationConfig& config() const { return config_; }
  bool active() const { return config_.active(); }
  // Restarts the noise stream (evaluation: one stream per episode seed).
  void seed(uint64_t seed) {
    rng_.seed(seed);
    normal_.reset();  // it keeps the second value of each pair it draws
  }

  // In place on a D x B block of task codes (one column per sample). No-op when
  // inactive; draws nothing for a constant or a true z. `task_params` (1 x B) holds
  // each sample's true task parameter, read only by the oracle; the one-argument form
  // throws std::logic_error for the oracle, which has nothing to read.
  void apply(Eigen::Ref<Eigen::MatrixXf> z,
             const Eigen::Ref<const Eigen::RowVectorXf>& task_params);
  void apply(Eigen::Ref<Eigen::MatrixXf> z);

  // The noise stream's state, for checkpoints (resuming must continue the stream).
  std::string rngState() const;
  // Throws std::runtime_error for text that is not an engine state.
  void setRngState(const std::string& text);

 private:
  LatentAblationConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<float> normal_{0.0f, 1.0f};
};

}  // namespace cemrl
