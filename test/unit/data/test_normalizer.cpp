#include <gtest/gtest.h>

#include "cemrl/data/normalizer.h"

namespace cemrl {
namespace {

TEST(Normalizer, StandardisesBufferFeatures) {
  ReplayBuffer buffer(1000, 1, 1, 1);
  std::mt19937_64 rng(1);
  std::normal_distribution<float> n(3.0f, 2.0f);
  for (int t = 1; t <= 1000; ++t) {
    buffer.add(1, t, Eigen::VectorXf::Constant(1, n(rng)), Eigen::VectorXf::Constant(1, 0.5f),
               n(rng), Eigen::VectorXf::Constant(1, n(rng)), false);
  }
  Normalizer norm(buffer.featureDim());
  norm.fit(buffer);
  EXPECT_NEAR(norm.mean()[0], 3.0f, 0.2f);
  EXPECT_NEAR(norm.stddev()[0], 2.0f, 0.2f);
  EXPECT_EQ(norm.stddev()[1], 1.0f) << "a constant feature is only centred";
  EXPECT_FLOAT_EQ(norm.mean()[1], 0.5f);

  std::vector<int> slots(1000);
  for (int i = 0; i < 1000; ++i) slots[i] = i;
  Eigen::MatrixXf f;
  buffer.gatherFeatures(slots, f);
  norm.apply(f);
  EXPECT_NEAR(f.row(0).mean(), 0.0f, 1e-4f);
  EXPECT_NEAR(std::sqrt(f.row(0).array().square().mean()), 1.0f, 1e-3f);
}

TEST(Normalizer, MaskedPaddingStaysZeroAndSetValidates) {
  Normalizer norm(2);
  norm.set(Eigen::Vector2f(1, 1), Eigen::Vector2f(2, 2));
  Eigen::MatrixXf f = Eigen::MatrixXf::Zero(2, 4);  // T = 2, B = 2
  f.col(1).setConstant(3.0f);
  Eigen::MatrixXf mask(2, 2);
  mask << 0, 1, 1, 1;
  norm.applyMasked(f, mask);
  EXPECT_EQ(f.col(0), Eigen::Vector2f(0, 0));
  EXPECT_EQ(f.col(1), Eigen::Vector2f(1, 1));
  EXPECT_EQ(f.col(2), Eigen::Vector2f(-0.5f, -0.5f));
  EXPECT_THROW(norm.set(Eigen::Vector2f(0, 0), Eigen::Vector2f(1, 0)), std::invalid_argument);
  EXPECT_THROW(norm.set(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 1, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
