#include "cemrl/model/latent_ablation.h"

#include <sstream>
#include <stdexcept>
#include <string>

namespace cemrl {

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
