#include <cmath>

#include <gtest/gtest.h>

#include "cemrl/control/sine_gait.h"

namespace cemrl {
namespace {

TEST(SineGait, FollowsItsFormulaWithinBounds) {
  const SineGait gait(2.0, 0.8, {0.0, M_PI / 2});
  Eigen::VectorXd a(2);
  gait.action(0.125, a);  // quarter period of 2 Hz
  EXPECT_NEAR(a[0], 0.8, 1e-12);
  EXPECT_NEAR(a[1], 0.0, 1e-12);
  for (double t = 0; t < 2; t += 0.01) {
    gait.action(t, a);
    EXPECT_LE(a.cwiseAbs().maxCoeff(), 0.8 + 1e-12);
  }
}

// gait_node sizes itself to the robot it answers: the cheetah keeps its grid-searched
// bound, the hopper (3 joints) and the ant (8) get the same pattern.
TEST(SineGait, DefaultPhasesAreTheCheetahsBoundForAnyJointCount) {
  const double q = M_PI / 2;
  EXPECT_EQ(SineGait::defaultPhases(6), (std::vector<double>{0, 0, 0, q, q, q}));
  EXPECT_EQ(SineGait::defaultPhases(3), (std::vector<double>{0, q, q}));
  EXPECT_EQ(SineGait::defaultPhases(8), (std::vector<double>{0, 0, 0, 0, q, q, q, q}));
  EXPECT_EQ(SineGait::defaultPhases(1), (std::vector<double>{q}));
  EXPECT_THROW(SineGait::defaultPhases(0), std::invalid_argument);
}

TEST(SineGait, RejectsBadSettings) {
  EXPECT_THROW(SineGait(2.0, 0.8, {}), std::invalid_argument);
  EXPECT_THROW(SineGait(0.0, 0.8, {0.0}), std::invalid_argument);
  EXPECT_THROW(SineGait(2.0, 1.5, {0.0}), std::invalid_argument);
  const SineGait gait(2.0, 0.8, {0.0, 1.0});
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(gait.action(0.0, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace cemrl
