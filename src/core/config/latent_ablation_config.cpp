#include "cemrl/config/latent_ablation_config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cemrl/io/config_reader.h"

namespace cemrl {

std::string LatentAblationConfig::describe() const {
  if (constant_z) return "constant z = 0";
  if (oracle_z) return "oracle z = true task";
  if (z_noise_std > 0.0) {
    std::ostringstream out;
    out << "z noise N(0, " << z_noise_std << "^2)";
    return out.str();
  }
  return "none";
}

LatentAblationConfig LatentAblationConfig::fromYaml(const YAML::Node& node) {
  LatentAblationConfig c;
  ConfigReader r(node, "ablation");
  c.z_noise_std = r.get("z_noise_std", c.z_noise_std);
  c.constant_z = r.get("constant_z", c.constant_z);
  c.oracle_z = r.get("oracle_z", c.oracle_z);
  c.seed = r.get("seed", c.seed);
  r.finish();
  c.validate();
  return c;
}

void LatentAblationConfig::validate() const {
  if (!std::isfinite(z_noise_std) || z_noise_std < 0.0) {
    throw std::invalid_argument("config ablation.z_noise_std must be finite and >= 0");
  }
  if (int(constant_z) + int(oracle_z) + int(z_noise_std > 0.0) > 1) {
    throw std::invalid_argument(
        "config ablation: constant_z, oracle_z and z_noise_std > 0 exclude each other "
        "(pick one)");
  }
}

}  // namespace cemrl
