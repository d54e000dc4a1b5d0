#include "cemrl/data/normalizer.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace cemrl {

Normalizer::Normalizer(int dim)
    : mean_(Eigen::VectorXf::Zero(dim)),
      std_(Eigen::VectorXf::Ones(dim)),
      inv_std_(Eigen::VectorXf::Ones(dim)) {}

void Normalizer::fit(const ReplayBuffer& buffer) {
  if (buffer.featureDim() != dim()) {
    throw std::invalid_argument("Normalizer::fit: buffer features have " +
                                std::to_string(buffer.featureDim()) + " dims, expected " +
                                std::to_string(dim()));
  }
  if (buffer.size() == 0) return;
  // Sums in double over chunks: float sums over a million transitions lose digits.
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(dim()), sum_sq = Eigen::VectorXd::Zero(dim());
  const int chunk = 4096;
  std::vector<int> slots;
  Eigen::MatrixXf features;
  for (int start = 0; start < buffer.size(); start += chunk) {
    const int n = std::min(chunk, buffer.size() - start);
    slots.resize(n);
    for (int i = 0; i < n; ++i) slots[i] = buffer.slot(start + i);
    buffer.gatherFeatures(slots, features);
    const Eigen::MatrixXd f = features.cast<double>();
    sum += f.rowwise().sum();
    sum_sq += f.array().square().matrix().rowwise().sum();
  }
  const double count = buffer.size();
  const Eigen::VectorXd mean = sum / count;
  const Eigen::VectorXd var = (sum_sq / count - mean.array().square().matrix()).cwiseMax(0.0);
  Eigen::VectorXf stddev = var.cwiseSqrt().cast<float>();
  for (int i = 0; i < dim(); ++i) {
    if (stddev[i] < 1e-6f) stddev[i] = 1.0f;
  }
  set(mean.cast<float>(), stddev);
}

void Normalizer::apply(Eigen::Ref<Eigen::MatrixXf> features) const {
  features = (features.colwise() - mean_).array().colwise() * inv_std_.array();
}

void Normalizer::applyMasked(Eigen::Ref<Eigen::MatrixXf> features,
                             const Eigen::MatrixXf& mask) const {
  apply(features);
  const Eigen::Index T = mask.rows();
  for (Eigen::Index b = 0; b < mask.cols(); ++b) {
    for (Eigen::Index k = 0; k < T; ++k) {
      if (mask(k, b) == 0.0f) features.col(b * T + k).setZero();
    }
  }
}

void Normalizer::set(const Eigen::VectorXf& mean, const Eigen::VectorXf& stddev) {
  if (mean.size() != dim() || stddev.size() != dim()) {
    throw std::invalid_argument("Normalizer::set: expected " + std::to_string(dim()) +
                                " values, got " + std::to_string(mean.size()) + "/" +
                                std::to_string(stddev.size()));
  }
  if (!mean.allFinite() || !stddev.allFinite() || (stddev.array() <= 0).any()) {
    throw std::invalid_argument("Normalizer::set: non-finite mean or non-positive std");
  }
  mean_ = mean;
  std_ = stddev;
  inv_std_ = stddev.cwiseInverse();
}

}  // namespace cemrl
