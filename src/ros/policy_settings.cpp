#include "cemrl_ros/policy_settings.h"

#include <stdexcept>

namespace cemrl_ros {

void PolicySettings::validate() const {
  if (ablation != "checkpoint" && ablation != "none" && ablation != "noise" &&
      ablation != "constant") {
    throw std::invalid_argument("~ablation must be checkpoint, none, noise or constant, got '" +
                                ablation + "'");
  }
  if (!(belief_timeout > 0)) {
    throw std::invalid_argument("~belief_timeout must be > 0 (s), got " +
                                formatValue(belief_timeout));
  }
  if (ablation == "noise") {
    cemrl::LatentAblationConfig noise;
    noise.z_noise_std = z_noise_std;
    try {
      noise.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("~z_noise_std: ") + e.what());
    }
  }
}

cemrl::LatentAblationConfig PolicySettings::ablationFor(
    const cemrl::LatentAblationConfig& trained, uint64_t seed) const {
  cemrl::LatentAblationConfig a;
  if (ablation == "checkpoint") {
    a = trained;
    if (a.oracle_z) {
      throw std::invalid_argument(
          "trained with ablation.oracle_z (the true task as z), a diagnostic the graph "
          "cannot run: the policy node has no true task; set ~ablation to none to act on "
          "the belief");
    }
  } else if (ablation == "noise") {
    a.z_noise_std = z_noise_std;
  } else if (ablation == "constant") {
    a.constant_z = true;
  }
  a.seed = seed;
  return a;
}

Settings PolicySettings::describe() const {
  return {{"deterministic", deterministic ? "true" : "false"},
          {"ablation", ablation},
          {"z_noise_std", formatValue(z_noise_std)},
          {"belief_timeout", formatValue(belief_timeout, "s")}};
}

}  // namespace cemrl_ros
