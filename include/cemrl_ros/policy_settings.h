#pragma once

#include <cstdint>
#include <string>

#include "cemrl/config/latent_ablation_config.h"
#include "cemrl_ros/reconfigure_record.h"

namespace cemrl_ros {

// What policy_node lets a user change while it runs (its startup parameters of the same
// names, then dynamic_reconfigure, cfg/Policy.cfg). Checked in one place for both, so
// that a bad request is refused with the same message a bad parameter stops the node
// with.
struct PolicySettings {
  bool deterministic = true;          // false: sampled actions
  std::string ablation = "checkpoint";  // checkpoint, none, noise or constant
  double z_noise_std = 5.0;           // of the noise ablation
  double belief_timeout = 0.1;        // s

  // Throws std::invalid_argument naming the parameter: an unknown ablation, a
  // belief_timeout that is not > 0, and with ablation noise a z_noise_std that is
  // negative or not finite.
  void validate() const;
  // The ablation to act with, seeded with `seed`: the model's `trained` one for
  // "checkpoint", else this one. Throws std::invalid_argument for a trained oracle_z
  // (the true task as z, which the graph does not have).
  cemrl::LatentAblationConfig ablationFor(const cemrl::LatentAblationConfig& trained,
                                          uint64_t seed) const;
  // deterministic, ablation, z_noise_std, belief_timeout (s), for the log and diagnostics.
  Settings describe() const;
};

}  // namespace cemrl_ros
