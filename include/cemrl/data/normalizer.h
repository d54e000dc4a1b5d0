#pragma once

#include "cemrl/eigen_core.h"

#include "cemrl/data/replay_buffer.h"

namespace cemrl {

// Per-feature standardisation of the encoder/decoder inputs [s, a, r, s'], with
// statistics over the replay buffer (refitted once per epoch). Features that never
// vary (std below 1e-6) are only centred.
class Normalizer {
 public:
  explicit Normalizer(int dim);

  void fit(const ReplayBuffer& buffer);
  // x <- (x - mean) / std for every column.
  void apply(Eigen::Ref<Eigen::MatrixXf> features) const;
  // Same on a batch of context windows; padded columns (mask 0) stay zero.
  void applyMasked(Eigen::Ref<Eigen::MatrixXf> features, const Eigen::MatrixXf& mask) const;

  int dim() const { return static_cast<int>(mean_.size()); }
  const Eigen::VectorXf& mean() const { return mean_; }
  const Eigen::VectorXf& stddev() const { return std_; }
  // From a checkpoint; throws std::invalid_argument on wrong sizes or non-positive std.
  void set(const Eigen::VectorXf& mean, const Eigen::VectorXf& stddev);

 private:
  Eigen::VectorXf mean_, std_, inv_std_;
};

}  // namespace cemrl
