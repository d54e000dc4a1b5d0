#include "cemrl/train/latent_ablation.h"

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

LatentAblation::LatentAblation(const LatentAblationConfig& config)
    : config_((config.validate(), config)), rng_(config.seed) {}

void LatentAblation::apply(Eigen::Ref<Eigen::MatrixXf> z,
                           const Eigen::Ref<const Eigen::RowVectorXf>& task_params) {
  if (!config_.oracle_z) {
    apply(z);
    return;
  }
  if (task_params.size() != z.cols() || z.rows() < 1) {
    throw std::invalid_argument("oracle z: " + std::to_string(task_params.size()) +
                                " task parameters for " + std::to_string(z.cols()) +
                                " codes of dimension " + std::to_string(z.rows()));
  }
  z.setZero();
  z.row(0) = task_params;
}

void LatentAblation::apply(Eigen::Ref<Eigen::MatrixXf> z) {
  if (config_.oracle_z) {
    throw std::logic_error("oracle z ablation applied without the true task parameters");
  }
  if (config_.constant_z) {
    z.setZero();
    return;
  }
  if (config_.z_noise_std <= 0.0) return;
  const float std = static_cast<float>(config_.z_noise_std);
  // Column by column, so that a batch draws the same numbers as the same codes one by one.
  for (Eigen::Index b = 0; b < z.cols(); ++b) {
    for (Eigen::Index d = 0; d < z.rows(); ++d) z(d, b) += std * normal_(rng_);
  }
}

std::string LatentAblation::rngState() const {
  std::ostringstream out;
  out << rng_ << ' ' << normal_;
  return out.str();
}

void LatentAblation::setRngState(const std::string& text) {
  std::istringstream in(text);
  std::mt19937_64 rng;
  std::normal_distribution<float> normal;
  in >> rng >> normal;
  if (!in) throw std::runtime_error("bad ablation noise state");
  rng_ = rng;
  normal_ = normal;
}

}  // namespace cemrl
