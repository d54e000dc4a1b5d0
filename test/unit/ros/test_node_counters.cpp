// The nodes' diagnostics counters (node_counters.h): rejections with a throttled log
// line per counter, latency over a period.
#include <gtest/gtest.h>

#include "cemrl_ros/node_counters.h"

namespace {

using cemrl_ros::LatencyStats;
using cemrl_ros::RejectCounter;

TEST(RejectCounter, CountsEveryRejectionAndThrottlesTheLogLine) {
  RejectCounter c(5.0);
  EXPECT_EQ(c.total(), 0u);
  EXPECT_EQ(c.last(), "(none)");
  EXPECT_TRUE(c.reject("NaN in state", 100.0)) << "the first one is logged";
  EXPECT_FALSE(c.reject("too short", 101.0));
  EXPECT_FALSE(c.reject("too short", 104.9));
  EXPECT_TRUE(c.reject("too long", 105.0)) << "one line per period";
  EXPECT_FALSE(c.reject("too long", 106.0));
  EXPECT_EQ(c.total(), 5u);
  EXPECT_EQ(c.last(), "too long");
}

TEST(RejectCounter, PeriodCountsAndIndependentCounters) {
  RejectCounter a, b;
  a.reject("x", 0.0);
  a.reject("x", 0.1);
  EXPECT_EQ(a.takePeriod(), 2u);
  EXPECT_EQ(a.takePeriod(), 0u);
  a.reject("y", 0.2);
  EXPECT_EQ(a.takePeriod(), 1u);
  EXPECT_EQ(a.total(), 3u);
  // Another counter's throttle is its own: its first rejection is logged.
  EXPECT_TRUE(b.reject("z", 0.3));
}

TEST(LatencyStats, MeanAndMaxPerPeriodMaxEver) {
  LatencyStats l;
  EXPECT_EQ(l.meanMs(), 0.0) << "no messages: 0, not NaN";
  l.add(0.001);
  l.add(0.003);
  EXPECT_DOUBLE_EQ(l.meanMs(), 2.0);
  EXPECT_DOUBLE_EQ(l.maxMs(), 3.0);
  EXPECT_EQ(l.count(), 2u);
  l.startPeriod();
  EXPECT_EQ(l.count(), 0u);
  EXPECT_EQ(l.maxMs(), 0.0);
  l.add(0.002);
  EXPECT_DOUBLE_EQ(l.meanMs(), 2.0);
  EXPECT_DOUBLE_EQ(l.maxMs(), 2.0);
  EXPECT_DOUBLE_EQ(l.maxEverMs(), 3.0);
}

}  // namespace
