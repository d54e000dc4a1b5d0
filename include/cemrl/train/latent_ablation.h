#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "cemrl/eigen_core.h"
#include <yaml-cpp/yaml.h>

namespace cemrl {

// The paper's ablations of the task code the policy sees (section 7.2): noise
// N(0, z_noise_std^2) added to the encoder's z (paper: std 5), or z replaced by the
// constant 0. And the opposite bound, not in the paper: z replaced by the true task
// parameter (the goal velocity or direction), which tells how much of a run's return
// is lost to the belief and how much to SAC. Only the policy's input changes; the
// encoder, its training and the relabelled latents in the replay buffer stay as they are.
struct LatentAblationConfig {
  double z_noise_std = 0.0;  // 0: no noise
  bool constant_z = false;   // true: the policy always sees z = 0
  bool oracle_z = false;     // true: z = (true task parameter, 0, ...)
  uint64_t seed = 0;         // of the noise; training mixes it with train.seed

  bool active() const { return constant_z || oracle_z || z_noise_std > 0.0; }
  // "none", "z noise N(0, 5^2)", "constant z = 0" or "oracle z = true task".
  std::string describe() const;

  // Reads the `ablation` mapping; unknown keys and bad values throw
  // std::invalid_argument naming them. Missing keys keep the defaults above.
  static LatentAblationConfig fromYaml(const YAML::Node& node);
  // Throws std::invalid_argument for a negative or non-finite std, or for more than one
  // switch at once (a constant or a true z has no noise to add).
  void validate() const;
};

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
