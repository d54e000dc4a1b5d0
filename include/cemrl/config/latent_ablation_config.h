#pragma once

#include <cstdint>
#include <string>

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

}  // namespace cemrl
